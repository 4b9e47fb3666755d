import pytest
import yaml

from ..conftest import PROBLEMS


@pytest.fixture(scope="module")
def small(tmp_path_factory):
    """(folder, problem file): ye2023 with a small transcription (72 nodes,
    3 harmonics, a 90-step march), quick enough for CLI tests."""
    tmp = tmp_path_factory.mktemp("cam")
    y = yaml.safe_load((PROBLEMS / "ye2023.yaml").read_text())
    y["cam"].update(nodes=72, harmonics=3, march_steps=90)
    f = tmp / "p.yaml"
    f.write_text(yaml.safe_dump(y))
    return tmp, f
