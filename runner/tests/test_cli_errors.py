"""The commands' errors on bad options: named by the option, exit 2, before
anything is flown or written."""

import pytest

from heli_cosim.cli.cosim import main


@pytest.mark.parametrize(
    "argv, message",
    [
        (["--rtol", "-1"], "argument --rtol: -1 is not > 0"),
        (["--atol", "nan"], "argument --atol: nan is not > 0"),
        (["--max-step", "0"], "argument --max-step: 0 is not > 0"),
        (["--max-step", "x"], "argument --max-step: 'x' is not a number"),
    ],
)
def test_a_tolerance_or_step_limit_not_above_0_is_refused_by_the_option(argv, message, capsys):
    with pytest.raises(SystemExit) as e:
        main(["--interface", "model-exchange", *argv])
    assert e.value.code == 2
    assert message in capsys.readouterr().err


def test_an_out_that_is_a_file_is_refused_before_anything_flies(tmp_path, capsys):
    mine = tmp_path / "results"
    mine.write_text("the user's own file")
    with pytest.raises(SystemExit) as e:
        main(["--out", str(mine)])
    assert e.value.code == 2
    err = capsys.readouterr().err
    assert f"heli-cosim: error: argument --out: {mine} exists and is not a directory" in err
    assert "Traceback" not in err and mine.read_text() == "the user's own file"
