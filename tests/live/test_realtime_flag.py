"""``--realtime`` is a flag with an optional factor: alone it means real time (1)."""

from __future__ import annotations

import pytest

from pschema.cli import optional_values


@pytest.mark.parametrize(("argv", "want"), [
    (["run", "exp01_touch", "--realtime"], ["run", "exp01_touch", "--realtime=1"]),
    (["run", "exp01_touch", "--realtime", "--live"], ["run", "exp01_touch", "--realtime=1", "--live"]),
    (["run", "--realtime", "exp01_touch"], ["run", "--realtime=1", "exp01_touch"]),
    (["run", "exp01_touch", "--realtime", "5"], ["run", "exp01_touch", "--realtime", "5"]),
    (["run", "exp01_touch", "--realtime", "0.5"], ["run", "exp01_touch", "--realtime", "0.5"]),
    (["run", "exp01_touch", "--realtime=2"], ["run", "exp01_touch", "--realtime=2"]),
    (["run", "x", "--", "--realtime"], ["run", "x", "--", "--realtime"]),
])
def test_realtime_alone_means_real_time(argv: list[str], want: list[str]) -> None:
    assert optional_values(argv) == want


def test_realtime_alone_paces_the_run_at_real_time(monkeypatch: pytest.MonkeyPatch,
                                                   tmp_path) -> None:  # type: ignore[no-untyped-def]
    import pschema.live.session as session
    from pschema.cli import main

    seen: dict = {}

    def fake_run_live(job, out, **kw):  # type: ignore[no-untyped-def]
        seen.update(kw)
        raise SystemExit(0)

    monkeypatch.setattr(session, "run_live", fake_run_live)
    with pytest.raises(SystemExit):
        main(["run", "exp01_touch", "--perception", "state", "--out", str(tmp_path),
              "--realtime"])
    assert seen["realtime"] == 1.0
