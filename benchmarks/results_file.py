"""Writing a benchmark's results file whose text from its "## Reading" heading on is
written by hand: the generated part is replaced, the reading kept."""
from pathlib import Path

READING = "\n## Reading"


def write_keeping_reading(path, text):
    """Write ``text`` to ``path``, followed by the hand-written reading of the file there
    now (from its "## Reading" heading on), if it has one."""
    path = Path(path)
    before = path.read_text() if path.exists() else ""
    if READING in before:
        text += "\n" + READING.lstrip("\n") + before.split(READING, 1)[1]
    path.write_text(text)
