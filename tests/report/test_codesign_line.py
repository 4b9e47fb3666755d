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
