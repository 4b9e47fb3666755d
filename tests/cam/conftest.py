import pytest

from ..conftest import FAST_CAM, problem_file


@pytest.fixture(scope="module")
def small(tmp_path_factory):
    """(folder, problem file): ye2023 with a small transcription (72 nodes,
    3 harmonics, a 90-step march), quick enough for CLI tests."""
    tmp = tmp_path_factory.mktemp("cam")
    return tmp, problem_file(tmp, "ye2023", **FAST_CAM)
