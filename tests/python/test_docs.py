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
