"""coverage_nav.evaluation.results_file: every docs/results/ file says what, where and how."""
import subprocess
import sys

from coverage_nav.evaluation import results_file


def test_a_results_file_names_tool_command_commit_machine_and_settings(tmp_path, monkeypatch):
    monkeypatch.setenv("COVERAGE_NAV_ROOT", str(tmp_path))
    out = tmp_path / "docs" / "results" / "x.md"
    results_file.write(str(out), "bench_x", "Speed of x", {"iterations": 20, "pinned to CPU 0": True},
                       results_file.table(["case", "ms"], [["small", results_file.cell(0.25, "{:.2f}")],
                                                           ["big", results_file.cell(None)]]),
                       argv=[str(tmp_path / "scripts" / "bench_x"), "--results", "docs/results/x.md"])
    text = out.read_text().splitlines()
    assert text[0] == "# Speed of x"
    assert "- tool: `scripts/bench_x`" in text
    assert "- command: `scripts/bench_x --results docs/results/x.md`" in text   # relative to the root
    for key in ("- date: ", "- commit: ", "- machine: "):
        assert any(line.startswith(key) for line in text), key
    machine = next(line for line in text if line.startswith("- machine: "))
    assert "cores" in machine and "load average" in machine
    assert "- settings: iterations 20; pinned to CPU 0 yes" in text
    assert text[-3:] == ["|---|---|", "| small | 0.25 |", "| big | – |"]


def test_the_commit_is_read_from_git_with_a_dirty_flag(tmp_path):
    def git(*args):
        subprocess.run(["git", *args], cwd=tmp_path, check=True, capture_output=True)
    git("init", "-q")
    (tmp_path / "a.txt").write_text("1\n")
    git("add", "a.txt")
    git("-c", "user.name=t", "-c", "user.email=t@t", "commit", "-qm", "one")
    clean = results_file.git_commit(str(tmp_path))
    assert len(clean["commit"]) == 40 and clean["short"] == clean["commit"][:7] and not clean["dirty"]
    (tmp_path / "a.txt").write_text("2\n")
    dirty = results_file.git_commit(str(tmp_path))
    assert dirty["dirty"] and dirty["changed"] == ["a.txt"] and dirty["commit"] == clean["commit"]


def test_run_json_returns_the_last_line_as_figures(capsys):
    rc, fig = results_file.run_json([sys.executable, "-c", "print('warming up'); print('{\"ms\": 1.5}')"])
    assert rc == 0 and fig == {"ms": 1.5}
    assert "warming up" in capsys.readouterr().out
    rc, fig = results_file.run_json([sys.executable, "-c", "print('no json'); raise SystemExit(3)"])
    assert rc == 3 and fig is None
