"""od.Study: each derived result made once, by one path, and kept (issue 25 item 1)."""

from types import SimpleNamespace

import pytest

import optdesign as od
from optdesign.errors import UserError
from optdesign.model import Design
from tests.conftest import TABLE2


def counting_cam(monkeypatch):
    """The cam stage's transcription stubbed (each call recorded, a fresh one each time), and its march."""
    import optdesign.cam.run as cam_run

    made = []

    def transcribe(problem, design, spec, tol=None):
        made.append((design, spec.nodes))
        return SimpleNamespace(design=design, transcription=SimpleNamespace(L=34.9),
                               solution=SimpleNamespace(profile=f"profile {len(made)}"), tracking=None)

    monkeypatch.setattr(cam_run, "transcribe", transcribe)
    monkeypatch.setattr(cam_run, "with_march", lambda problem, t: SimpleNamespace(march="marched", **vars(t)))
    return made


def test_a_cam_asked_for_twice_is_made_once(ye2023, monkeypatch):
    made = counting_cam(monkeypatch)
    study = od.Study(ye2023)
    first = study.cam("baseline")
    assert study.cam("baseline", method="march").outcome is first.outcome  # the method only chooses the export
    assert study.cam("baseline", waveform_tolerance=5.0).outcome is first.outcome  # the verdict's, not the cam's
    assert study.made_cam("baseline") == (Design(**TABLE2).with_(L=34.9), "profile 1")  # the co-design's: the same
    assert len(made) == 1
    study.cam("baseline", nodes=72)  # other settings: another cam
    assert [n for _, n in made] == [ye2023.cam.nodes, 72]
    assert od.Study(ye2023).cam("baseline").outcome is not first.outcome  # one study, one set of results


def test_known_designs_stand_in_for_their_searches(ye2023, monkeypatch):
    import optdesign.design.optimize as design_optimize

    monkeypatch.setattr(design_optimize, "design_search", lambda problem: pytest.fail("searched"))
    robust = Design(r0=1.6, r1=1.2, r3=1.9, d=10.15, L=34.7)
    study = od.Study(ye2023, designs={"robust": robust})
    assert study.design("robust") is robust and study.design("baseline") == Design(**TABLE2)
    with pytest.raises(UserError, match="designs: unknown design nominal"):
        od.Study(ye2023, designs={"nominal": robust})
    with pytest.raises(UserError, match="--design 'best': use baseline, optimum or robust"):
        study.design("best")
    with pytest.raises(UserError, match="--roller 'square': use circle or cam"):
        study.loads("baseline", "square")
