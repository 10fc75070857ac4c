"""The run summary's lines that set this run's mass against each reference design."""
from rvw_framework.cli.tables import reference_mass_lines


def test_per_cent_against_each_reference_with_its_state():
    # 3,570.5 kg against the best-known 3,389.75 kg: +5.33 %; against Table 4 (2,693.26 kg): +32.57 %
    lines = reference_mass_lines(3570.5, [3389.75, 2693.26], ["best_known_paper", "table4_optimum"], [True, False])
    assert lines[0] == "mass 3,570.5 kg: +5.3 % against best_known_paper (3,389.8 kg, feasible here)"
    assert lines[1].startswith("mass 3,570.5 kg: +32.6 % against table4_optimum (2,693.3 kg, ")
    assert "infeasible" in lines[1]


def test_a_lighter_run_reads_negative():
    assert reference_mass_lines(3380.0, [3389.75], ["best"], [True])[0].startswith("mass 3,380.0 kg: -0.3 % against best")


def test_mass_against_a_reference_that_is_not_a_positive_mass_is_nan_not_an_error():
    """A reference design without a usable mass (zero, negative or NaN: a toy study, a failed
    evaluation) must not stop the summary or the report with a ZeroDivisionError."""
    import math

    from rvw_framework.evaluation.diagnosis import percent_against

    assert percent_against(3570.5, 3389.75) == 100.0 * (3570.5 / 3389.75 - 1.0)
    for bad in (0.0, -1.0, float("nan")):
        assert math.isnan(percent_against(3570.5, bad))
    assert "nan %" in reference_mass_lines(3570.5, [0.0], ["toy"], [True])[0]
