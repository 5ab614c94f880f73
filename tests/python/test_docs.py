"""The Python docs quote the results kept in results/ as they are."""
import json

from conftest import SOURCE_DIR


def test_the_docs_quote_the_python_results():
    table = (SOURCE_DIR / "results" / "python-corridor" / "table.txt").read_text()
    crossing = json.loads((SOURCE_DIR / "results" / "python-crossing" / "crossing.json").read_text())
    for doc in ("docs/python.md", "docs/results.md"):
        text = (SOURCE_DIR / doc).read_text()
        assert "```\n" + table + "```" in text, f"{doc} does not quote results/python-corridor/table.txt"
        for name, value in crossing.items():
            assert f"| {value:,.1f} |" in text, f"{doc} does not give {name} = {value:,.1f}"
    summaries = sorted((SOURCE_DIR / "results" / "python-corridor").glob("*.summary.json"))
    assert len(summaries) == 6
    resets = {p.name: json.loads(p.read_text())["counters"]["hard_resets"] for p in summaries}
    assert str([resets[f"lnt-seed{s}.summary.json"] for s in range(3)]) in table


def test_the_docs_quote_the_safety_wrappers_example():
    import dqn_safety_wrapper  # examples/python (conftest.py)

    folder = SOURCE_DIR / "results" / "python-safety-wrapper"
    table = (folder / "table.txt").read_text()
    runs = json.loads((folder / "runs.json").read_text())
    assert dqn_safety_wrapper.table(runs) == table  # the kept table is its runs' table
    text = (SOURCE_DIR / "docs" / "python.md").read_text()
    assert "```\n" + table + "```" in text, "docs/python.md does not quote results/python-safety-wrapper/table.txt"
    for r in runs:
        if r["mode"] == "wrapped":
            summary = json.loads((folder / f"wrapped-seed{r['seed']}.summary.json").read_text())
            assert summary["counters"]["hard_resets"] == r["hard_resets"]
            assert summary["counters"]["forward_steps"] == r["forward_steps"]
    mean = {m: sum(r["hard_resets"] for r in runs if r["mode"] == m) for m in ("plain", "wrapped")}
    assert f"needed {round(100 * mean['wrapped'] / mean['plain'])}% of the hard resets" in text


def test_the_docs_quote_the_real_time_loops_runs():
    import importlib.util

    spec = importlib.util.spec_from_file_location("real_time_table", SOURCE_DIR / "bench" / "real_time_table.py")
    real_time_table = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(real_time_table)
    folder = SOURCE_DIR / "results" / "real-time-cheetah"
    table = (folder / "real_time.md").read_text()
    assert real_time_table.table(folder) == table  # the kept table is its summaries' table
    text = (SOURCE_DIR / "docs" / "performance.md").read_text()
    assert table in text, "docs/performance.md does not quote results/real-time-cheetah/real_time.md"
