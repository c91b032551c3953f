"""The regression's statistical test, measured (issue 21, "A statistical test with stated power").

harness/regression/comparison.py judges every NOBM point of a nightly campaign with Welch's t
on the batch means after the inlet ramp, Holm over all tested points of the campaign at
FAMILY_WISE_ALPHA, and reports the minimum detectable difference (MDD) at 80 % power. Here,
on synthetic campaigns whose batch means are independent normal draws
(tests/fixtures/synthetic_batch_means.py), over repeated draws:

* an unchanged campaign goes red at most at the stated family-wise rate;
* one quantity shifted by 1.5 x its reported MDD is flagged in at least 80 % of the draws,
  and a single point shifted by its true MDD in about 80 % (the MDD means what it says);
* a start-up ramp inside the averaging window is dropped, or the quantity is refused with
  a line, and a trend left in the kept batch means is reported;
* a baseline without batch means falls back to CI overlap with a line, the smoke tier to
  its tolerances with a line.
The reference for the slope test is scipy's linregress (an independent implementation).
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from scipy import stats

from fixtures.synthetic_batch_means import N_POINTS, RUNS, SyntheticProtocol, campaign, n_points, sigma_of
from harness.regression.batch_test import FAMILY_WISE_ALPHA, POWER, ComparisonContext, first_batch_after, Protocol
from harness.regression.baseline import format_table
from harness.regression.comparison import compare_results
from harness.spec.startup import ramp_end, spec_facts
from harness.toolchain_env import REPO_ROOT
from postproc.batch_trend import batch_trend
from postproc.mean_difference import minimum_detectable_difference

CONSTANT_INLET = ComparisonContext(inlet_ramp_end={key: 0.0 for key in RUNS},
                                   headline_quantities={"muller": ["void_fraction"], "link": ["particle_vertical_velocity"]})
DRAWS = 300


def _binomial_upper(p: float, n: int) -> float:
    """p + 3 standard errors of a share over n draws: a bound a correct rate stays under."""
    return p + 3.0 * np.sqrt(p * (1 - p) / n)


def _by_key(comparison: dict[str, Any]) -> dict[tuple[str, str, str], dict[str, Any]]:
    return {(q["case"], q["run_id"], q["name"]): q for q in comparison["quantities"]}


def test_unchanged_campaign_is_green_at_the_family_wise_rate() -> None:
    rng = np.random.default_rng(21)
    red = 0
    for _ in range(DRAWS):
        comparison = compare_results(campaign(rng), campaign(rng), CONSTANT_INLET)
        assert comparison["statistical_test"]["family_size"] == n_points()
        red += not comparison["passed"]
    share = red / DRAWS
    # Holm keeps the family-wise rate at or below alpha; with independent points it is
    # close to it (1 - (1 - alpha/m)^m = 0.049), so a correct test is neither far above
    # nor dead (0 of 300).
    assert share <= _binomial_upper(FAMILY_WISE_ALPHA, DRAWS), f"{red} of {DRAWS} unchanged campaigns went red"
    assert red >= 3, f"only {red} of {DRAWS} red: the test is far more conservative than stated"


def test_shift_of_one_and_a_half_mdd_at_one_quantity_is_flagged_four_times_in_five() -> None:
    rng = np.random.default_rng(2121)
    target = ("muller", "U0.9", "void_fraction_y31.625")
    # One point of the quantity moved by 1.5 x the MDD the comparison reports for it (a
    # whole profile moved would be found through its 16 points even with a wrong MDD).
    reported = _by_key(compare_results(campaign(rng), campaign(rng), CONSTANT_INLET))[target]["mdd_per_point"][5]
    assert reported is not None and reported > 0
    shift = np.zeros(N_POINTS)
    shift[5] = 1.5 * reported
    flagged = other = 0
    for _ in range(DRAWS):
        comparison = compare_results(campaign(rng, shifts={target: shift}), campaign(rng), CONSTANT_INLET)
        q = _by_key(comparison)
        flagged += q[target]["verdict"] == "fail"
        other += any(v["verdict"] == "fail" for k, v in q.items() if k != target)
    assert flagged / DRAWS >= POWER, f"a 1.5 x MDD shift was flagged in {flagged} of {DRAWS} draws"
    assert other / DRAWS <= _binomial_upper(FAMILY_WISE_ALPHA, DRAWS), f"unchanged quantities flagged in {other} draws"


def test_one_point_shifted_by_its_true_mdd_is_flagged_with_the_stated_power() -> None:
    # The MDD is the power statement itself: a single point moved by the MDD of its true
    # standard error, at the per-point level Holm's first step uses, is found ~80 % of the time.
    rng = np.random.default_rng(4242)
    protocol = SyntheticProtocol()
    target = ("link", "B1", "particle_vertical_velocity_y15")
    se = sigma_of(target[2]) * np.sqrt(2.0 / protocol.n_batches)
    mdd = float(minimum_detectable_difference([se], [2.0 * (protocol.n_batches - 1)],
                                              alpha=FAMILY_WISE_ALPHA / n_points())[0])
    shift = np.zeros(N_POINTS)
    shift[5] = mdd
    found = sum(
        _by_key(compare_results(campaign(rng, shifts={target: shift}), campaign(rng), CONSTANT_INLET))[target]["verdict"] == "fail"
        for _ in range(DRAWS))
    assert 0.70 <= found / DRAWS <= 0.90, f"a point shifted by its MDD was flagged in {found} of {DRAWS} draws"


NIGHTLY_MULLER = SyntheticProtocol(discard=0.25, batch_length=0.5, n_batches=5)  # cases/muller/spec.yaml nightly


def test_averaging_window_inside_the_ramp_is_refused_with_a_line() -> None:
    rng = np.random.default_rng(7)
    # Müller's nightly window 0.25-2.75 s; U0.9's inlet ramps until 2 s: one batch after it.
    context = ComparisonContext(inlet_ramp_end={key: (2.0 if key == ("muller", "U0.9") else 0.0) for key in RUNS})
    comparison = compare_results(campaign(rng, protocol=NIGHTLY_MULLER), campaign(rng, protocol=NIGHTLY_MULLER), context)
    refused = [q for q in comparison["quantities"] if q["verdict"] == "refused"]
    assert {(q["case"], q["run_id"]) for q in refused} == {("muller", "U0.9")}
    assert len(refused) == 3 and comparison["n_refused"] == 3
    assert all("before the inlet ramp ends at 2 s: 1 of 5 batches" in q["reasons"][0] for q in refused)
    assert all(q["verdict"] == "pass" for q in comparison["quantities"] if q["run_id"] != "U0.9")
    text = format_table(comparison)
    assert "muller/U0.9 3 quantities (void_fraction_y16.5, ...): the baseline's averaging window starts at 0.25 s" in text
    assert "3 refused (not judged)" in text


def test_batches_inside_the_ramp_are_dropped_before_the_test() -> None:
    # U0.6 ramps until 1 s: batches 0.25-0.75 and 0.75-1.25 are start-up. A campaign whose
    # start-up batches differ wildly from the baseline's but whose flow after the ramp is
    # unchanged passes; the same difference after the ramp fails.
    rng = np.random.default_rng(8)
    context = ComparisonContext(inlet_ramp_end={key: (1.0 if key == ("muller", "U0.6") else 0.0) for key in RUNS})
    target = ("muller", "U0.6", "void_fraction_y16.5")
    assert first_batch_after(Protocol(0.25, 0.5, 5), 1.0) == 2
    startup = np.zeros((NIGHTLY_MULLER.n_batches, N_POINTS))
    startup[:2] = 0.2  # the bed still expanding in the first two batches
    draws, flagged_startup, flagged_after = 40, 0, 0
    for _ in range(draws):
        base = campaign(rng, protocol=NIGHTLY_MULLER)
        now = campaign(rng, protocol=NIGHTLY_MULLER)
        bm = now["runs"][0]["quantities"][0]
        for j, d in enumerate(bm["diagnostics"]):
            d["batch_means"] = list(np.asarray(d["batch_means"]) + startup[:, j])
        q = _by_key(compare_results(now, base, context))[target]
        assert "batches before the inlet ramp ends (1 s) dropped: 3 baseline and 3 campaign batches tested" in q["warnings"]
        flagged_startup += q["verdict"] == "fail"
        moved = campaign(rng, protocol=NIGHTLY_MULLER, shifts={target: 0.2})
        flagged_after += _by_key(compare_results(moved, base, context))[target]["verdict"] == "fail"
    assert flagged_startup <= 2, f"start-up batches decided {flagged_startup} of {draws} verdicts"
    assert flagged_after >= 0.8 * draws, f"a shift after the ramp was flagged in {flagged_after} of {draws}"


def test_a_trend_left_in_the_batch_means_is_reported() -> None:
    rng = np.random.default_rng(9)
    target = ("link", "B2", "void_fraction_y31.625")
    comparison = compare_results(campaign(rng, drift={target: 0.05}), campaign(rng), CONSTANT_INLET)
    q = _by_key(comparison)[target]
    assert q["trend"]["campaign"], q
    assert any(w.startswith("campaign batch means trend at") for w in q["warnings"])
    assert "warning: link/B2 void_fraction_y31.625: campaign batch means trend" in format_table(comparison)
    others = [v for k, v in _by_key(comparison).items() if k != target]
    assert not any(v.get("trend", {}).get("campaign") or v.get("trend", {}).get("baseline") for v in others)


def test_slope_test_matches_scipy_linregress() -> None:
    rng = np.random.default_rng(10)
    y = rng.normal(0.0, 1.0, size=(8, 5)) + 0.3 * np.arange(8)[:, None] * np.array([0, 0.2, 0.5, 1, 2])
    y[3, 2] = np.nan  # an empty batch keeps the others' place in time
    trend = batch_trend(y)
    for j in range(5):
        ok = np.isfinite(y[:, j])
        ref = stats.linregress(np.arange(8)[ok], y[ok, j])
        assert trend.slope_per_batch[j] == pytest.approx(ref.slope, rel=1e-12, abs=0)
        assert trend.p_value[j] == pytest.approx(ref.pvalue, rel=1e-9, abs=0)
    assert np.isnan(batch_trend(np.ones((6, 1))).p_value[0])  # equal batch means: nothing to test
    assert np.isnan(batch_trend(np.array([1.0, 2.0])).p_value[0])  # fewer than 3 batches


def test_baseline_without_batch_means_falls_back_to_ci_overlap_with_a_line() -> None:
    rng = np.random.default_rng(11)
    base = campaign(rng)
    for q in base["runs"][2]["quantities"]:
        for d in q["diagnostics"]:
            del d["batch_means"]
    comparison = compare_results(campaign(rng), base, CONSTANT_INLET)
    fallback = [q for q in comparison["quantities"] if q["method"] == "ci-overlap"]
    assert {(q["case"], q["run_id"]) for q in fallback} == {("link", "B1")}
    assert all("the baseline has no batch means: fell back to 95 % CI overlap" in q["warnings"][0] for q in fallback)
    assert any("3 NOBM quantit(ies) without batch means on one side" in n for n in comparison["notes"])
    assert comparison["statistical_test"]["family_size"] == n_points() - 3 * N_POINTS


def test_smoke_tier_says_it_compares_by_tolerance() -> None:
    rng = np.random.default_rng(12)
    smoke = SyntheticProtocol(discard=0.02, batch_length=0.01, n_batches=3)
    comparison = compare_results(campaign(rng, "smoke", smoke), campaign(rng, "smoke", smoke), CONSTANT_INLET)
    assert {q["method"] for q in comparison["quantities"]} == {"tolerance"}
    assert comparison["statistical_test"]["applies"] is False
    text = format_table(comparison)
    assert "note: smoke tier: 3 batches of 10 ms per point are too few for a batch-means test" in text
    assert "muller/U0.6 void_fraction_y16.5: none (smoke tier: compared by tolerance, no test)" in text


def test_headline_mdd_is_reported_per_run() -> None:
    rng = np.random.default_rng(13)
    comparison = compare_results(campaign(rng), campaign(rng), CONSTANT_INLET)
    rows = {(h["case"], h["run_id"], h["name"]): h for h in comparison["headline_mdd"]}
    assert set(rows) == {(c, r, n) for c, r in RUNS for n in ("void_fraction_y16.5", "void_fraction_y31.625")
                         if c == "muller"} | {(c, r, "particle_vertical_velocity_y15") for c, r in RUNS if c == "link"}
    m = n_points()
    for (_, _, name), h in rows.items():
        # about the MDD of the true standard error at dof 18 (equal batches and variances)
        true = minimum_detectable_difference([sigma_of(name) * np.sqrt(0.2)], [18.0], alpha=FAMILY_WISE_ALPHA / m)[0]
        assert h["mdd"] == pytest.approx(true, rel=0.25), h
        assert h["per_point_alpha"] == pytest.approx(FAMILY_WISE_ALPHA / m, rel=1e-12, abs=0)
    assert "minimum detectable difference (80 % power) of the headline quantities:" in format_table(comparison)


def test_ramp_ends_come_from_the_case_specs() -> None:
    assert ramp_end([(0.0, 0.4), (1.0, 0.6)]) == 1.0 and ramp_end([(0.0, 0.6)]) == 0.0
    nightly = json.loads((REPO_ROOT / "cases" / "baselines" / "nightly" / "results.json").read_text())
    facts = spec_facts(nightly, REPO_ROOT)
    assert not facts.notes
    # the nightly tier's ramp, 4 x faster (reduce.schedule_scale 0.25): 0.4 -> 0.6 m/s at
    # 0.25 s, where U0.6 stops, -> 0.9 m/s at 0.5 s
    assert facts.inlet_ramp_end[("muller", "U0.6")] == 0.25
    assert facts.inlet_ramp_end[("muller", "U0.9")] == 0.5
    assert facts.inlet_ramp_end[("goldschmidt", "X1_0.25_seed1")] == 2.0
    assert facts.inlet_ramp_end[("link", "B1")] == 0.0
    assert facts.headline_quantities["muller"] == ["void_fraction"]


def test_compare_reads_the_specs_and_prints_the_test_and_the_headline_mdd(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    # The committed nightly baseline against itself, as `harness compare` runs it (the
    # spec context of harness/commands/compare.py, then run_compare): the specs are read;
    # Müller U0.9 (window 0.75-2.75 s, ramp to 0.5 s) is tested, no quantity refused. (With
    # the nightly baseline before 2026-12-25, window 0.25-2.75 s and the ramp to 2 s, its
    # 11 quantities were refused: 1 of 5 batches after the ramp.)
    from harness.commands.compare import spec_context
    from harness.regression.baseline import run_compare

    campaign_dir = tmp_path / "nightly"
    campaign_dir.mkdir()
    baseline = REPO_ROOT / "cases" / "baselines" / "nightly" / "results.json"
    (campaign_dir / "results.json").write_text(baseline.read_text())
    comparison, _ = run_compare(campaign_dir, baseline, None, spec_context(campaign_dir))
    out = capsys.readouterr().out
    assert "test: Welch t on the batch means after the inlet ramp" in out
    assert "averaging window starts at" not in out
    assert "link/B1 particle_vertical_velocity_y15: " in out and "median of 14 points" in out
    assert comparison["n_refused"] == 0 and comparison["passed"] is True
    muller_u09 = [q for q in comparison["quantities"] if (q["case"], q["run_id"]) == ("muller", "U0.9")]
    assert muller_u09 and all(q["method"] == "welch-holm" and q["n_tested"] > 0 for q in muller_u09
                              if q["name"].startswith("void_fraction")), muller_u09
    assert json.loads((campaign_dir / "comparison.json").read_text())["headline_mdd"]


def test_report_shows_the_mdd_beside_the_verdict(tmp_path: Path) -> None:
    # The report's regression section (report/tables.py, both templates): the test in words,
    # the MDD table of the headline quantities, the notes; an older comparison.json
    # (no statistical_test) keeps the CI-overlap sentence and has no MDD table.
    from report.tables import power_table, regression_method_text, regression_notes

    rng = np.random.default_rng(14)
    context = ComparisonContext(inlet_ramp_end={key: (2.0 if key == ("muller", "U0.9") else 0.0) for key in RUNS},
                                headline_quantities=CONSTANT_INLET.headline_quantities)
    comparison = compare_results(campaign(rng, protocol=NIGHTLY_MULLER), campaign(rng, protocol=NIGHTLY_MULLER), context)
    table = power_table(comparison)
    assert table is not None and len(table.rows) == 2 * 2 + 2
    cells = {(r[0], r[1], r[2]): r for r in table.rows}
    assert cells[("muller", "U0.9", "void_fraction_y16.5")][3].startswith("none: refused: the baseline's averaging window")
    assert cells[("muller", "U0.9", "void_fraction_y16.5")][6] == "refused"
    assert cells[("link", "B1", "particle_vertical_velocity_y15")][3].endswith(" m/s")
    text = regression_method_text(comparison)
    assert "Holm step-down over every tested point" in text and f"(m = {comparison['statistical_test']['family_size']})" in text
    assert any("refused" in n for n in regression_notes(comparison))
    old = {k: v for k, v in comparison.items() if k not in ("statistical_test", "headline_mdd", "notes")}
    assert power_table(old) is None and "CI no longer overlaps" in regression_method_text(old)
    # nothing tested (the smoke tier compares by tolerance): no table of "none" rows
    untested = {**comparison, "headline_mdd": [{**h, "mdd": None, "verdict": "none", "n_tested": 0,
                                                "why_none": "smoke tier: compared by tolerance, no test"}
                                               for h in comparison["headline_mdd"]]}
    assert power_table(untested) is None
    refused_only = {**untested, "headline_mdd": [*untested["headline_mdd"][:-1],
                                                 {**untested["headline_mdd"][-1], "verdict": "refused"}]}
    assert power_table(refused_only) is not None  # a refusal is news
    templates = REPO_ROOT / "report" / "templates"
    for name in ("report.html.j2", "report.tex.j2"):
        source = (templates / name).read_text()
        assert "power_table" in source and "regression_method" in source and "regression_notes" in source
