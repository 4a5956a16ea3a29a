"""One docs page's Python session (tests/docs/test_snippets.py): runs the page's python blocks one after
another in one namespace, as a reader's interpreter would, in the folder it is started in.

Reads one JSON request a line from stdin, {"name": "page.md#3", "code": "..."}, and answers each on its
original stdout with {"ok": true} or {"ok": false, "error": traceback}. Everything the blocks print
(Python, the C libraries, the processes they start) goes to the log file named by the first argument.
"""

from __future__ import annotations

import json
import linecache
import os
import sys
import traceback


def main() -> None:
    answers = os.fdopen(os.dup(1), "w")
    log = os.open(sys.argv[1], os.O_WRONLY | os.O_CREAT | os.O_APPEND)
    os.dup2(log, 1)
    os.dup2(log, 2)
    sys.stdout = os.fdopen(1, "w", buffering=1)
    sys.stderr = os.fdopen(2, "w", buffering=1)
    sys.path[0] = os.getcwd()  # as in an interactive session: modules a block writes here import
    namespace: dict[str, object] = {"__name__": "__main__"}
    for line in sys.stdin:
        request = json.loads(line)
        name, code = request["name"], request["code"]
        linecache.cache[name] = (len(code), None, code.splitlines(True), name)
        try:
            exec(compile(code, name, "exec"), namespace)
            answer: dict[str, object] = {"ok": True}
        except BaseException:  # a block's SystemExit is its failure too
            answer = {"ok": False, "error": traceback.format_exc()}
        sys.stdout.flush()
        sys.stderr.flush()
        answers.write(json.dumps(answer) + "\n")
        answers.flush()


if __name__ == "__main__":
    main()
