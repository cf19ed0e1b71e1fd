"""experiments/animation/report.py: the committed README's tables are what it writes from the
committed results, policy summaries and held-out rooms (a results file changed without its README
fails here)."""

from tests.scripts import load_script


def test_the_animation_readme_is_what_report_writes():
    report = load_script("animation/report.py", "animation_report")
    report.main(["--check"])  # exits naming the stale README
