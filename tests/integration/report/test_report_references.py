"""The run report sets the optimum beside every reference design of the study (the paper study:
the best-known optimum and Table 4), with the optimum's mass against each in per cent."""
from pathlib import Path

import rvw_framework as rvw
from rvw_framework.report.html import HtmlReport
from rvw_framework.report.sections import comparison_section

ROOT = Path(__file__).resolve().parents[3]


def test_one_table_with_a_column_per_reference_and_the_mass_against_each():
    study = rvw.load_study(ROOT / "studies" / "quick.yaml")
    ev = study.evaluate()
    lighter = study.evaluate({"rn": 0.3, "alpha_deg": 42.0})
    heavier = study.evaluate({"tps_nose_m": 0.15, "tps_knee_m": 0.12})
    rep = HtmlReport("t")
    comparison_section(rep, study, ev, [lighter, heavier], "Optimum", ["ref_a", "ref_b"])
    html = rep.render()
    assert '<section id="reference-comparison">' in html and "Optimum beside ref_a, ref_b" in html
    row = html.split("Optimum&#x27;s mass against it", 1)[1].split("</tr>", 1)[0]
    cells = [c.split("</td>")[0] for c in row.split("<td>")[1:]]
    assert cells[:1] == ["%"] and cells[1] == "-"
    assert cells[2] == f"{100.0 * (ev.mass_kg / lighter.mass_kg - 1.0):+.2f}"
    assert cells[3] == f"{100.0 * (ev.mass_kg / heavier.mass_kg - 1.0):+.2f}"
    assert float(cells[3]) < 0.0  # thicker TPS: the default design is lighter than it
    assert html.count("Feasible") + html.count("Infeasible") >= 3  # a verdict for each of the three
