"""A campaign's output directory: identity checks on --resume, one writer at a
time, parts whole or absent, no run id twice."""

import os
import textwrap

import pyarrow.parquet as pq
import pytest

from heli_cosim.campaign.spec import CampaignError
from heli_cosim.campaign.store import Store, fmu_files
from heli_cosim.campaign.validate import load
from heli_cosim.campaign.worker import ChunkResult

BODY = """
    [parameters]
    "controller.gamma_f" = [0.02, 1.0, 2.0]
    [metrics]
    keep = ["p_e_rms_45_60"]
"""


@pytest.fixture
def campaign(tmp_path, md_files):
    controller, plant = md_files

    def make(body: str = BODY):
        path = tmp_path / "c.toml"
        path.write_text(f'[fmus]\ncontroller = "{controller}"\nplant = "{plant}"\n' + textwrap.dedent(body))
        return load(str(path))

    return make


def rows(c, ids):
    runs = {r.run_id: r for r in c.runs()}
    return [
        {"run_id": i, "seed": runs[i].seed, **dict(runs[i].values), "p_e_rms_45_60": 0.1 * i, "status": "ok",
         "message": "", "wall_time_s": 0.5, "worker": "w"}
        for i in ids
    ]


def test_resume_reopens_only_the_same_campaign_and_fmus(campaign, tmp_path):
    c = campaign()
    out = str(tmp_path / "out")
    s = Store(out)
    m = s.open(c, fmu_files(c), resume=False)
    assert m["runs"] == 3 and m["campaign"] == c.text
    s.write_part(c, ChunkResult(rows(c, [0, 1])))
    assert s.done() == {0, 1}
    # a second writer is refused while the first holds the directory
    with pytest.raises(CampaignError, match="another heli-campaign is writing"):
        Store(out).open(c, fmu_files(c), resume=True)
    s.close()
    with pytest.raises(CampaignError, match="already holds a campaign"):
        Store(out).open(c, fmu_files(c), resume=False)
    s = Store(out)
    assert s.open(c, fmu_files(c), resume=True)["campaign_sha256"] == c.sha256
    s.close()
    other = campaign(BODY.replace("2.0]", "3.0]"))
    with pytest.raises(CampaignError, match="is not the campaign file"):
        Store(out).open(other, fmu_files(other), resume=True)
    c2 = campaign()
    with open(c2.plant, "a") as f:
        f.write("<!-- another build -->\n")
    with pytest.raises(CampaignError, match="the plant FMU changed"):
        Store(out).open(c2, fmu_files(c2), resume=True)


def test_a_directory_that_flew_nothing_starts_anew(campaign, tmp_path):
    c = campaign()
    out = str(tmp_path / "out")
    Store(out).open(c, fmu_files(c), resume=False)  # e.g. its cluster was never reached
    s = Store(out)
    s.open(c, fmu_files(c), resume=False)
    s.close()
    with pytest.raises(CampaignError, match="holds no campaign.json"):
        Store(str(tmp_path / "elsewhere")).open(c, fmu_files(c), resume=True)


def test_merge_sorts_by_run_id_and_refuses_a_run_twice(campaign, tmp_path):
    c = campaign()
    s = Store(str(tmp_path / "out"))
    s.open(c, fmu_files(c), resume=False)
    s.write_part(c, ChunkResult(rows(c, [2])))
    s.write_part(c, ChunkResult(rows(c, [0, 1])))
    table = s.merge(c)
    assert table.column("run_id").to_pylist() == [0, 1, 2]
    assert pq.read_table(tmp_path / "out" / "results.parquet").equals(table)
    assert table.schema.names[:3] == ["run_id", "seed", "controller.gamma_f"]
    assert not [n for n in os.listdir(tmp_path / "out" / "parts") if n.endswith(".tmp")]
    s.write_part(c, ChunkResult(rows(c, [1])))
    with pytest.raises(CampaignError, match=r"run ids written twice: \[1\]"):
        s.merge(c)


def test_an_output_directory_other_users_can_write_to_is_refused(campaign, tmp_path, monkeypatch):
    c = campaign()
    out = tmp_path / "shared"
    out.mkdir()
    os.chmod(out, 0o777)  # parts planted there would be merged as this campaign's runs
    with pytest.raises(CampaignError, match=r"output directory: .*shared is open to other users \(mode 777\)"):
        Store(str(out)).open(c, fmu_files(c), resume=False)
    os.chmod(out, 0o755)
    link = tmp_path / "link"
    link.symlink_to(out)  # a link to one's own directory is fine
    s = Store(str(link))
    s.open(c, fmu_files(c), resume=False)
    s.close()
    owner = os.stat(out).st_uid
    monkeypatch.setattr(os, "geteuid", lambda: owner + 1)
    with pytest.raises(CampaignError, match=f"belongs to uid {owner}, not to this user"):
        Store(str(out)).open(c, fmu_files(c), resume=True)


def test_resume_refuses_a_directory_of_other_columns(campaign, tmp_path):
    c = campaign()
    out = str(tmp_path / "out")
    s = Store(out)
    m = s.open(c, fmu_files(c), resume=False)
    m["columns"] = [n for n in m["columns"] if not n.endswith("_sha256")]  # as before the SHA-256 columns
    s.write_manifest(m)
    s.close()
    with pytest.raises(
        CampaignError, match=r"other columns \(controller_sha256, plant_sha256\): start a new output directory"
    ):
        Store(out).open(c, fmu_files(c), resume=True)
