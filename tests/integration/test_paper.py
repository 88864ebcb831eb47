"""iceload paper: a tiny study on two Dask workers, its report, reuse, and a failed cell."""
import json

import pytest

from iceload.cli import main
from iceload.studies.paper import RunSpec, execute, plan
from iceload.studies.report import write_report

# 512 particles, the ice edge at the structure: contact within 0.1 s (about 3200 steps); a
# short ramp and start-up window so that the crushing peak falls within the run
TINY = {"ice.spacing": 0.25, "ice.length": 4.0, "ice.width": 4.0, "ice.gap": 0.0,
        "time.end": 0.1, "time.output_interval": 1.0e-3, "time.ramp": 0.02,
        "time.startup": 0.02}


@pytest.fixture(scope="module")
def study(tmp_path_factory):
    out = tmp_path_factory.mktemp("paper")
    specs = plan(["smooth", "ring"], ["symmetric", "total_lagrangian"], TINY,
                 study_setting=False)
    bad = RunSpec("pyramids", "symmetric", tuple(sorted({
        **TINY, "structure.shape": "mesh", "structure.mesh.file": "/nonexistent/leg.stl"}.items())))
    outcomes = execute(specs + [bad], out, workers=2, progress=lambda s: None)
    return out, specs, bad, outcomes


def test_tiny_study_completes_and_reports(study):
    out, specs, bad, outcomes = study
    by = {o.spec.name: o for o in outcomes}
    for s in specs:
        assert by[s.name].status == "completed", by[s.name].message
        summary = json.loads((out / s.name / "summary.json").read_text())
        assert summary["end_time"] == pytest.approx(0.1, rel=0.01)
        assert summary["method"] == s.method and summary["peak_horizontal_force"] > 0
    assert by[bad.name].status == "failed" and "leg.stl" in by[bad.name].message
    report = write_report(out, outcomes, TINY, 1.0).read_text()
    table = report.split("## Table 3")[1].split("## Sustained")[0]
    rows = [r for r in table.splitlines() if r.startswith("| smooth") or r.startswith("| ring")]
    assert len(rows) == 2
    for r in rows:   # every cell filled with a number and its share, ours and the study's
        cells = [c.strip() for c in r.strip("|").split("|")][1:]
        assert len(cells) == 4 and all("%" in c for c in cells), r
    failed_row = [r for r in table.splitlines() if r.startswith("| pyramids")][0]
    assert "failed" in failed_row and "leg.stl" in failed_row
    assert "ISO 19906" in report and "Croasdale" in report and "## Discussion" in report
    assert "Ralston" in report
    for m in ("symmetric", "total_lagrangian"):
        assert (out / f"history-{m}.png").exists()


def test_second_call_reuses_finished_runs(study):
    out, specs, _, _ = study
    lines = []
    again = execute(specs, out, workers=2, progress=lines.append)
    assert [o.status for o in again] == ["reused"] * len(specs)
    # a changed override is a different run: not reused
    changed = plan(["smooth"], ["symmetric"], {**TINY, "time.end": 0.09}, study_setting=False)
    from iceload.studies.paper import reusable
    assert reusable(changed[0], out / changed[0].name) is None


def test_a_hand_edited_run_is_not_reused(study, tmp_path):
    """A made-up peak in summary.json, or an edited loads.csv, is not taken into a table:
    the run's checksums no longer match, so the study runs it again."""
    import shutil
    from iceload.simulation.run_folder import check_seal
    from iceload.studies.paper import folder_action, reusable
    out, specs, _, _ = study
    spec = specs[0]
    for edit in ("summary", "loads", "list"):
        run = tmp_path / edit
        shutil.copytree(out / spec.name, run)
        assert reusable(spec, run) is not None
        summary = json.loads((run / "summary.json").read_text())
        if edit == "summary":
            summary["peak_horizontal_force"] = 9.99e6
            (run / "summary.json").write_text(json.dumps(summary))
            assert "summary.json was changed" in check_seal(run)[1]
        elif edit == "loads":
            with open(run / "loads.csv", "a") as fh:
                fh.write("0.2,9990000,0,0,0,0,0\n")
            assert "loads.csv was changed" in check_seal(run)[1]
        else:
            (run / "summary.json").write_text(json.dumps([summary]))
            assert "not a JSON object" in check_seal(run)[1]
        assert reusable(spec, run) is None
        action = folder_action(spec, run)           # said on the console before it runs
        assert action.startswith("replaces ") and check_seal(run)[1] in action


def test_a_killed_run_is_resumed_from_its_checkpoint(study, tmp_path):
    """A study run stopped half way (here by time.max_steps; SIGTERM and SIGKILL leave the
    same checkpoint) goes on from its checkpoint when the study is called again, and ends
    with the rows of the run that went straight through."""
    from iceload.simulation.runner import run_case
    out, specs, _, _ = study
    spec = specs[0]
    part = tmp_path / "again"
    stopped = run_case(spec.case().with_overrides({"time.max_steps": 1500}),
                       part / spec.name, threads=1)
    assert stopped.summary["status"] == "stopped"
    said = []
    [o] = execute([spec], part, workers=1, progress=said.append)
    assert any("resumes from its checkpoint at t = " in line for line in said), said
    assert o.status == "completed", o.message
    assert o.summary["resumed_at"] == [pytest.approx(stopped.summary["end_time"])]
    assert (part / spec.name / "loads.csv").read_bytes() == \
        (out / spec.name / "loads.csv").read_bytes()


def test_a_task_run_again_on_a_finished_run_reuses_it(study):
    """A Dask worker that lost its scheduler is restarted and its task run again: if its run
    had finished in the meantime, the task returns that run ("reused"), its rows untouched,
    instead of running it again from t = 0 (which lost a two-hour run)."""
    from iceload.studies.paper import run_one
    out, specs, _, _ = study
    spec = specs[0]
    before = (out / spec.name / "loads.csv").read_bytes()
    o = run_one(spec, str(out / spec.name))
    assert o.status == "reused" and o.summary["status"] == "completed"
    assert (out / spec.name / "loads.csv").read_bytes() == before


def test_paper_cli_rejects_unknown_shape(capsys):
    assert main(["paper", "--shapes", "cone"]) == 2
    assert "cone" in capsys.readouterr().err


def test_sensitivity_runs_go_to_their_own_folders_and_into_the_report(study):
    """A variant's runs (as sensitivity_plan makes them) run beside the study's, in
    sensitivity/<variant>/, are reused on a second call, and fill the report's section."""
    from iceload.studies.paper import SENSITIVITY
    out, specs, _, outcomes = study
    v = SENSITIVITY["penalty-x4"]
    items = tuple(sorted({**TINY, "contact.penalty_scale": 4.0}.items()))
    extra = [RunSpec(sh, "symmetric", items, v.name) for sh in ("smooth", "ring")]
    got = execute(extra, out, workers=2, progress=lambda s: None)
    for o in got:
        assert o.status == "completed", o.message
        summary = json.loads((out / "sensitivity" / v.name / f"{o.spec.shape}-symmetric"
                              / "summary.json").read_text())
        assert summary["peak_horizontal_force"] > 0
    assert [o.status for o in execute(extra, out, workers=1, progress=lambda s: None)] == \
        ["reused", "reused"]
    report = write_report(out, outcomes + got, TINY, 1.0).read_text()
    section = report.split("## Sensitivity runs")[1].split("## Discussion")[0]
    row = [r for r in section.splitlines() if r.startswith("| contact 4x stiffer")]
    assert len(row) == 1 and "ring" in row[0] and "%" in row[0]
    # the study's own table is still the study's runs only
    table = report.split("## Table 3")[1].split("## Runs")[0]
    assert "sensitivity" not in table


def test_one_worker_runs_the_plan_in_its_order(tmp_path):
    """A study stopped part way must have the plan's first runs finished (whole rows of
    Table 3): Dask takes tasks submitted together in an order of its own, so the runs are
    handed out one per free worker in the plan's order. Four very short runs on one worker
    finish in order; on two workers the first to finish is one of the first two."""
    short = {**TINY, "time.end": 0.002, "time.ramp": 0.001, "time.startup": 0.001}
    specs = plan(["smooth", "ring"], ["symmetric", "total_lagrangian"], short,
                 study_setting=False)
    lines = []
    outcomes = execute(specs, tmp_path, workers=1, progress=lines.append)
    assert all(o.status == "completed" for o in outcomes), [o.message for o in outcomes]
    assert [line.split()[0] for line in lines] == [s.name for s in specs]
    lines = []
    outcomes = execute(specs, tmp_path / "two", workers=2, progress=lines.append)
    assert all(o.status == "completed" for o in outcomes), [o.message for o in outcomes]
    names = [line.split()[0] for line in lines]
    assert sorted(names) == sorted(s.name for s in specs)
    assert names[0] in {s.name for s in specs[:2]}
