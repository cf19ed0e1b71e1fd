"""A store written before the run config gained a field resumes: its rows become today's runs."""

from boxpush2d.ablation.runner import _register
from boxpush2d.ablation.store import Store
from boxpush2d.ablation.study import expand, load_study, run_id


def _older(config: dict) -> dict:
    """The config as a schema without two of today's fields wrote it."""
    old = dict(config)
    old.pop("init_from")
    old["network"] = {k: v for k, v in config["network"].items() if k != "normalize_observations"}
    return old


def test_rows_of_an_older_schema_become_the_runs_they_are(tmp_path, tiny_study):
    spec, base, _ = load_study(tiny_study())
    runs = expand(spec, base)
    with Store(tmp_path / "results.sqlite") as store:
        old = [(run_id(_older(c := r.config.model_dump(mode="json"))), r.variant, r.seed, _older(c)) for r in runs]
        assert not {o[0] for o in old} & {r.id for r in runs}  # the ids did change with the schema
        store.add_runs(old)
        store.finish(old[0][0], 12.0, {"": {"success_rate": 0.75}}, [(512, "success_rate", 0.5)])
        # a resume by code that did not adopt wrote a second, empty row for the finished run
        store.add_runs([("dup0", runs[0].variant, runs[0].seed, runs[0].config.model_dump(mode="json"))])
        _register(store, spec, runs)
        rows = {row.id: row for row in store.runs()}
        assert set(rows) == {r.id for r in runs}  # no run twice, nothing redone
        assert rows[runs[0].id].status == "done" and rows[runs[0].id].seconds == 12.0
        assert [r.status for r in store.runs()].count("pending") == len(runs) - 1
        assert store.metrics() == [(runs[0].variant, runs[0].seed, "", "success_rate", 0.75)]
        assert store.curves() == [(runs[0].variant, runs[0].seed, 512, "success_rate", 0.5)]
        assert rows[runs[0].id].config == runs[0].config.model_dump(mode="json")


def test_a_row_of_another_variant_or_no_schema_is_left_alone(tmp_path, tiny_study):
    spec, base, _ = load_study(tiny_study())
    runs = expand(spec, base)
    with Store(tmp_path / "results.sqlite") as store:
        c = _older(runs[0].config.model_dump(mode="json"))
        store.add_runs([("aaaa", "renamed", runs[0].seed, c), ("bbbb", runs[1].variant, runs[1].seed, {"algo": 3})])
        _register(store, spec, runs)
        ids = {row.id for row in store.runs()}
        assert {"aaaa", "bbbb"} <= ids and ids - {"aaaa", "bbbb"} == {r.id for r in runs}
