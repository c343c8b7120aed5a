"""A campaign's figures from its table (synthetic rows of a 3-axis grid)."""

import math
import textwrap

import matplotlib.image
import pyarrow as pa

from heli_cosim.campaign.figures import make_figures
from heli_cosim.campaign.store import schema
from heli_cosim.campaign.validate import load


def test_histograms_scatters_and_maps_with_a_panel_per_further_axis(tmp_path, md_files):
    controller, plant = md_files
    path = tmp_path / "c.toml"
    path.write_text(
        f'[fmus]\ncontroller = "{controller}"\nplant = "{plant}"\n'
        + textwrap.dedent(
            """
            [parameters]
            "controller.gamma_f" = [0.02, 0.2, 2.0]
            "controller.kappa_f_z" = [2.0, 5.0]
            "plant.mass_drop_fraction" = [0.4, 0.0]

            [metrics]
            keep = ["p_e_rms_45_60", "e_R_peak_after_1s", "finite"]

            [figures]
            maps = ["p_e_rms_45_60"]
            """
        )
    )
    c = load(str(path))
    rows = []
    for run in c.runs():
        v = dict(run.values)
        broken = v["controller.gamma_f"] == 0.02 and v["plant.mass_drop_fraction"] == 0.4
        rows.append(
            {
                "run_id": run.run_id, "seed": run.seed, **v,
                "p_e_rms_45_60": 28.5 if broken else 0.1 / v["controller.kappa_f_z"],
                "e_R_peak_after_1s": 0.03 * (1 + math.log10(v["controller.gamma_f"] / 0.02)),
                "finite": True, "status": "broken" if broken else "ok", "message": "", "wall_time_s": 0.5,
                "worker": "w",
            }
        )
    written = make_figures(c, pa.Table.from_pylist(rows, schema=schema(c)), str(tmp_path / "figures"))
    names = sorted(p.rsplit("/", 1)[1] for p in written)
    assert names == [
        "histograms.png", "map_p_e_rms_45_60.png", "vs_controller_gamma_f.png", "vs_controller_kappa_f_z.png",
        "vs_plant_mass_drop_fraction.png",
    ]
    # the map: one panel per value of the third axis (the mass drop), side by side
    height, width, _ = matplotlib.image.imread(str(tmp_path / "figures" / "map_p_e_rms_45_60.png")).shape
    assert (width, height) == (round(2 * 4.6 * 110), round(3.9 * 110))


def test_no_figures_and_no_error_when_every_run_broke_before_it_had_metrics(tmp_path, md_files):
    controller, plant = md_files
    path = tmp_path / "c.toml"
    path.write_text(
        f'[fmus]\ncontroller = "{controller}"\nplant = "{plant}"\n'
        '[parameters]\n"controller.gamma_f" = [0.02, 0.2]\n"controller.kappa_f_z" = [2.0, 5.0]\n'
    )
    c = load(str(path))
    rows = [
        {"run_id": run.run_id, "seed": run.seed, **dict(run.values), "status": "broken",
         "message": "cannot load/instantiate plant FMU", "wall_time_s": 0.1, "worker": "w"}
        for run in c.runs()
    ]
    assert make_figures(c, pa.Table.from_pylist(rows, schema=schema(c)), str(tmp_path / "figures")) == []
