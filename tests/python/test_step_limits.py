"""A communication step that would need an absurd number of RK4 substeps is
refused at once with an error, not a hang, and the instance steps on."""

import time

import pytest
from fmpy import extract, read_model_description
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import FMU2Slave


@pytest.mark.parametrize("which", ["plant_fmu", "controller_fmu"])
def test_huge_step_is_an_error_not_a_hang(which, request, tmp_path):
    path = request.getfixturevalue(which)
    md = read_model_description(path)
    fmu = FMU2Slave(
        guid=md.guid,
        unzipDirectory=extract(path, str(tmp_path)),
        modelIdentifier=md.coSimulation.modelIdentifier,
        instanceName="limits",
    )
    fmu.instantiate()
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    started = time.perf_counter()
    with pytest.raises(FMICallException):
        fmu.doStep(currentCommunicationPoint=0.0, communicationStepSize=1e300)
    # Measured: microseconds. Before the limit this call never returned.
    assert time.perf_counter() - started < 5.0
    # A failed doStep puts the instance in the error state (FMI 2.0); reset
    # brings it back and it steps normally.
    fmu.reset()
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    fmu.doStep(currentCommunicationPoint=0.0, communicationStepSize=1e-3)
    fmu.terminate()
    fmu.freeInstance()
