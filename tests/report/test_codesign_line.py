"""The co-design's line says why the sequential route is kept (issue 27 item 17)."""

import pytest

from optdesign.report.stages import codesign_notes


@pytest.mark.parametrize("success, status, note", [
    (True, "Solve_Succeeded", "; the NLP lost to the sequential route, which is kept"),
    (False, "Maximum_Iterations_Exceeded",
     "; the NLP did not converge (IPOPT Maximum_Iterations_Exceeded): the sequential route is kept"),
])
def test_the_line_says_whether_the_nlp_lost_or_did_not_converge(success, status, note):
    """sjtu2022's line said 'the NLP lost' where IPOPT hit its iteration limit."""
    rec = {"fell_back_to_sequential": True, "nlp": {"success": success, "exit_status": status},
           "meets_target": True, "target_yield": 0.95}
    assert codesign_notes(rec) == note


def test_an_infeasible_loaded_nlp_names_the_point_and_amount():
    """Under stroke.judged: loaded the co-design NLP holds one row per point: when it
    fails, the line names the worst rows (codesign.run's what_broke) with the amount."""
    rec = {"fell_back_to_sequential": True, "meets_target": True, "target_yield": 0.95,
           "nlp": {"success": False, "exit_status": "Infeasible_Problem_Detected",
                   "what_broke": "loaded_stroke at 10 Hz, 0.8 k by 0.3127"}}
    assert codesign_notes(rec) == ("; the NLP did not converge (IPOPT Infeasible_Problem_Detected; worst: "
                                   "loaded_stroke at 10 Hz, 0.8 k by 0.3127): the sequential route is kept")
