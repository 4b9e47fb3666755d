"""Operating points a hostile user writes (issue 27 item 3, on issue 23's surface):
each bad point is one line, exit 2, naming its field and the amount."""

import pytest
import yaml

from optdesign.cli import main
from tests.conftest import PROBLEMS


def _file(tmp_path, points):
    d = yaml.safe_load((PROBLEMS / "ye2023-flight.yaml").read_text())
    d["loads"]["points"] = points
    f = tmp_path / "p.yaml"
    f.write_text(yaml.safe_dump(d))
    return f


@pytest.mark.parametrize("points, message", [
    ([{"frequency_hz": 10, "name": "a"}, {"frequency_hz": 11, "name": "a"}],
     "points: the name 'a' is given to more than one point"),  # failures name a point by its name
    ([{"frequency_hz": 10, "pretension_um": 1e300}], "loads.points.0.pretension_um: Input should be less than or equal to 10000"),
    ([{"frequency_hz": 10, "bogus": 1}],
     "loads.points.0.bogus: unknown key (valid: name, frequency_hz, voltage, stiffness, pretension_um, wing)"),
])
def test_a_bad_point_is_one_line(tmp_path, capsys, points, message):
    assert main(["simulate", str(_file(tmp_path, points)), "-o", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1, err
