"""cli/common.py: one-line errors (argparse's and YAML's), the --workers clamp (issue 22)."""
from __future__ import annotations

import pytest

from g500_onshore.cli import main
from g500_onshore.cli.common import clamp_workers


def _rc(argv: list[str]) -> int:
    try:
        return main(argv)
    except SystemExit as exc:                     # argparse's errors leave through Parser.error
        return int(exc.code)


@pytest.mark.parametrize("argv", [
    ["coverage", "--corner1", "0,0"],                                   # missing options
    ["coverage", "--corner1", "0,0", "--corner2", "1,1", "--width", "x", "--radius", "1"],
    ["simulate", "--mode", "nope"],
    ["simulate", "--bogus"],
    ["campaign"],
    ["campaign", "x.yaml", "--workers", "0"],
    ["ident-data"],
    ["nope"],
])
def test_argparse_errors_are_one_line_without_usage(argv, capsys) -> None:
    assert _rc(argv) == 2
    err = capsys.readouterr().err
    lines = err.strip().splitlines()
    assert len(lines) == 1 and "usage:" not in err, err
    cmd = argv[0] if argv[0] != "nope" else ""
    assert lines[0].startswith(f"g500 {cmd}: error: " if cmd and cmd != "nope" else "g500")


@pytest.mark.parametrize("option", ["--mission", "--scenario", "--coefficients", "campaign"])
def test_yaml_syntax_errors_are_file_line_col_in_one_line(option, tmp_path, capsys) -> None:
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: x\nlink: {delay: [0.1\n")
    argv = ["campaign", str(bad)] if option == "campaign" else ["simulate", option, str(bad)]
    assert _rc(argv) == 2
    lines = capsys.readouterr().err.strip().splitlines()
    assert len(lines) == 1, lines
    assert lines[0].startswith(f"g500 {argv[0]}: error: {bad}:3:1: ") and "is not valid YAML" in lines[0]


def test_workers_beyond_the_cpus_are_clamped_with_a_note(capsys) -> None:
    assert clamp_workers(64, 2, "campaign") == 2
    assert capsys.readouterr().err.strip() == "g500 campaign: --workers 64: this machine has 2 CPUs, using 2"
    assert clamp_workers(2, 2, "campaign") == 2 and clamp_workers(None, 3, "campaign") == 3
    assert clamp_workers(1, 1, "campaign") == 1 and capsys.readouterr().err == ""
