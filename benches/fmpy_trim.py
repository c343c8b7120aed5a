"""Wall time of a trim through fmpy (heli-trim's Newton method on the FMU's
derivatives with its exact Jacobian): the FMU loaded and initialised, and the
Newton solve alone, best of --runs, for hover of HeliPlant and 10 m/s forward
flight of HeliPlantHiFi. The target: a trim in at most 1 s.

    .venv/bin/python benches/fmpy_trim.py [--runs 5]
"""

import argparse
import time
from pathlib import Path

from heli_cosim.operating_point import OperatingPoint
from heli_cosim.trim import Flight, TrimProblem, solve

ROOT = Path(__file__).resolve().parent.parent


def main() -> None:
    p = argparse.ArgumentParser()
    p.add_argument("--runs", type=int, default=5)
    args = p.parse_args()
    for fmu, flight in (
        ("HeliPlant.fmu", Flight()),
        ("HeliPlantHiFi.fmu", Flight(velocity=(10.0, 0.0, 0.0))),
    ):
        load, newton = [], []
        for _ in range(args.runs):
            t0 = time.perf_counter()
            plant = OperatingPoint(str(ROOT / "dist" / fmu), "plant")
            t1 = time.perf_counter()
            trim = solve(TrimProblem(plant, flight))
            t2 = time.perf_counter()
            plant.close()
            load.append(t1 - t0)
            newton.append(t2 - t1)
        print(
            f"trim {fmu} {flight.describe()}: load+initialise {min(load) * 1e3:.1f} ms, "
            f"Newton {min(newton) * 1e3:.1f} ms ({trim.iterations} iterations, residual {trim.residual:.1e}); "
            f"total {min(a + b for a, b in zip(load, newton)) * 1e3:.1f} ms (target <= 1000 ms)"
        )


if __name__ == "__main__":
    main()
