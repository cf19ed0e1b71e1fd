"""The demo command end to end on a tiny study: scenes sheet, study, report, video, viewer."""

import pytest
from typer.testing import CliRunner

from boxpush2d.cli import app


@pytest.fixture(scope="module")
def demo(tmp_path_factory):
    """One `boxpush2d demo` of a one-seed tiny study: (its output, its printed output); the tests only read it."""
    from tests.ablation.conftest import write_tiny_study

    tmp = tmp_path_factory.mktemp("demo")
    out = tmp / "out"
    study = write_tiny_study(tmp / "study.yaml", seeds=(0,))
    result = CliRunner().invoke(app, ["demo", "--out", str(out), "--study", str(study), "--per-family", "1"])
    assert result.exit_code == 0, result.output
    return out, result.output


def test_demo_runs_a_study_and_writes_its_report(demo):
    out, output = demo
    report = out / "study" / "report.md"
    assert report.exists() and "report:" in output
    text = report.read_text()
    assert "full" in text and "rays_4" in text and "boxpush2d report" in text
    assert (out / "scenes.png").exists() and (out / "study" / "summary.json").exists()
    assert list((out / "study" / "videos").glob("*.mp4")) and list((out / "study" / "figures").glob("*.png"))


def test_viewer_labels_a_studys_runs_by_variant_and_seed(demo):
    from boxpush2d.render.viewer import find_runs

    out, _ = demo  # the demo's study: run by run_study with the default workers
    assert sorted(find_runs(out / "study")) == ["full / seed 0", "rays_4 / seed 0"]
