"""Bad input on every command: exit code 2 and one line on stderr, never a traceback.

Commands landing later (control, predict, simulate, study, paper) add their rows here.
"""

import pytest

from panelflutter.cli import main

BAD = {
    "boundary": [
        (["-n", "0"], "--elements"),
        (["-n", "-3"], "--elements"),
        (["-n", "2.5"], "--elements"),
        (["-n", "four"], "--elements"),
        (["-n", "4", "--bc", "xx"], "bc = 'xx'"),
        (["-n", "4", "--bc", "ff"], "bc = 'ff'"),
        (["-n", "4", "--inplane", "nan"], "--inplane"),
        (["-n", "4", "--inplane", "inf"], "--inplane"),
        (["-n", "4", "--lambda-max", "-1"], "--lambda-max"),
        (["-n", "4", "--lambda-max", "0"], "--lambda-max"),
        (["-n", "4", "--lambda-max", "nan"], "--lambda-max"),
        (["-n", "4", "--damping", "-0.5"], "--damping"),
        (["-n", "4", "--damping", "inf"], "--damping"),
        (["-n", "4", "--nosuch"], "No such option"),
    ],
    "sweep": [
        (["-n", "0", "--lambda-max", "10"], "--elements"),
        (["-n", "2.5", "--lambda-max", "10"], "--elements"),
        (["-n", "4", "--bc", "sx", "--lambda-max", "10"], "bc = 'sx'"),
        (["-n", "4", "--lambda-max", "-10"], "--lambda-max"),
        (["-n", "4", "--lambda-max", "inf"], "--lambda-max"),
        (["-n", "4", "--lambda-max", "10", "--points", "1"], "--points"),
        (["-n", "4", "--lambda-max", "10", "--modes", "0"], "--modes"),
        (["-n", "4", "--lambda-max", "10", "--inplane", "-inf"], "--inplane"),
        (["-n", "4", "--lambda-max", "10", "--inner-product", "dot"], "--inner-product"),
        (["-n", "4", "--lambda-max", "10", "--out", "/nonexistent/x.csv"], "does not exist"),
        (["-n", "4", "--lambda-max", "10", "--png", "/nonexistent/fig"], "does not exist"),
        (["-n", "4"], "--lambda-max"),
    ],
    "run": [
        ([], "CASE.toml"),
        (["a.toml", "b.toml"], "unexpected extra argument"),
    ],
}

CASES = [(cmd, args, needle) for cmd, rows in BAD.items() for args, needle in rows]


@pytest.mark.parametrize(
    ("cmd", "args", "needle"), CASES, ids=[f"{c}:{' '.join(a)}" for c, a, _ in CASES]
)
def test_bad_input_exit_2_one_line(capsys, cmd, args, needle):
    code = main([cmd, *args])
    out, err = capsys.readouterr()
    assert code == 2, err
    assert out == ""
    assert err.count("\n") == 1 and err.startswith("panelflutter: error: ")
    assert "Traceback" not in err
    assert needle in err


def test_output_file_in_unwritable_place(capsys, tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("x")
    code = main(["sweep", "-n", "4", "--lambda-max", "10", "--out", str(blocker / "x.csv")])
    _, err = capsys.readouterr()
    assert code == 2 and err.count("\n") == 1 and "does not exist" in err
