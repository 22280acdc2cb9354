"""What check_headers.py and check_doc_samples.py share: a command's failure as text, and the
count of the checks, one line each and a summary."""
import subprocess


def failure(cmd: list) -> str:
    """"" when the command succeeds, else the command and its output."""
    r = subprocess.run([str(c) for c in cmd], capture_output=True, text=True)
    return "" if r.returncode == 0 else " ".join(map(str, cmd)) + "\n" + r.stdout + r.stderr


class Tally:
    """The checks of one tool: each printed as it passes or fails, then one summary line."""

    def __init__(self, tool: str):
        self.tool, self.total, self.failed = tool, 0, 0

    def note(self, where: str, error: str, passed: str, failed: str) -> None:
        self.total += 1
        if error:
            self.failed += 1
            print(f"{self.tool}: {where}: {failed}:\n{error}")
        else:
            print(f"{self.tool}: {where}: {passed}")

    def fail(self, text: str) -> None:
        """A failure that is not one of the checks (nothing found to check)."""
        self.failed += 1
        print(f"{self.tool}: {text}")

    def status(self, what: str) -> int:
        """The summary line; the exit status, 0 when nothing failed."""
        print(f"{self.tool}: {self.total} {what}, {self.failed} failed")
        return 1 if self.failed else 0
