"""The demo command end to end on a tiny study: scenes sheet, study, report, video, viewer."""

from typer.testing import CliRunner

from boxpush2d.cli import app


def test_demo_runs_a_study_and_writes_its_report(tiny_study, tmp_path):
    study = tiny_study(seeds=(0,))
    out = tmp_path / "out"
    result = CliRunner().invoke(app, ["demo", "--out", str(out), "--study", str(study), "--per-family", "1"])
    assert result.exit_code == 0, result.output
    report = out / "study" / "report.md"
    assert report.exists() and "report:" in result.output
    text = report.read_text()
    assert "full" in text and "rays_4" in text and "boxpush2d report" in text
    assert (out / "scenes.png").exists() and (out / "study" / "summary.json").exists()
    assert list((out / "study" / "videos").glob("*.mp4")) and list((out / "study" / "figures").glob("*.png"))


def test_viewer_labels_a_studys_runs_by_variant_and_seed(tiny_study, tmp_path):
    from boxpush2d.ablation.runner import run_study
    from boxpush2d.render.viewer import find_runs

    out = run_study(tiny_study(seeds=(0,)), tmp_path / "study", workers=2, progress=False)
    assert sorted(find_runs(out)) == ["full / seed 0", "rays_4 / seed 0"]
