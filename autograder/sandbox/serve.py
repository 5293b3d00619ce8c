"""Process C's loop: run the student's cells, then answer ``student.call`` requests with plain data.
"""
from __future__ import annotations

import json
import os

from autograder.sandbox.wire import MAX_FRAME, recv_frame, recv_json, send_frame, send_json


def _serve(sock, features):
    from autograder import plain, runner

    try:
        header = recv_json(sock)
        _, notebook_bytes = recv_frame(sock)
    except Exception:
        os._exit(0)
    os.environ["COURSE_STUDENT_ID"] = str(header.get("student_id", ""))
    skip = set(header.get("skip") or [])
    # The lab's rules are resolved to code before any student code runs; the watcher is held only
    # here (no module global leads to it).
    forbidden = tuple(str(p) for p in header.get("forbid") or [])
    watcher = None
    if forbidden:
        from autograder.rules import Watcher

        try:
            watcher = Watcher(forbidden)
        except Exception as exc:  # the kit's declaration is wrong: grading must stop, loudly
            send_json(sock, {"op": "ready", "notebook_error": None, "cell_errors": [], "features": features,
                             "rules_error": f"{type(exc).__name__}: {exc}"[:500]})
            os._exit(0)
    cell_timeout = float(header.get("cell_timeout") or 30)
    try:
        nb = runner.read_notebook(notebook_bytes)
    except runner.NotebookError as exc:
        send_json(sock, {"op": "ready", "notebook_error": str(exc), "features": features})
        nb = None
    ns = runner.fresh_namespace()
    me = os.getpid()
    from autograder.execution import figures_unarranged, keep_alarm_handler

    # for the child's whole life (its cells and the calls after them): nobody sees its figures, and
    # every limited call finds its alarm handler in place
    figures_unarranged().__enter__()
    keep_alarm_handler()
    if nb is not None:
        cells = [(i, s) for i, s in runner.student_cells(nb) if i not in skip]
        errors = []
        os.environ[runner.GRADING_FLAG] = "1"
        me = os.getpid()
        for index, src in cells:
            send_json(sock, {"op": "cell", "index": index})
            errors += runner.execute_cells([(index, src)], ns, cell_timeout=cell_timeout)
            if os.getpid() != me:  # a process the student forked must not go on as the server
                os._exit(0)
        try:
            import matplotlib.pyplot as plt

            plt.close("all")
        except Exception:
            pass
        send_json(sock, {"op": "ready", "cell_errors": errors[:50], "notebook_error": None, "features": features})
    while True:
        try:
            msg = recv_json(sock)
        except Exception:
            break
        if msg.get("op") != "call":
            break
        name = str(msg.get("name"))
        try:
            args = plain.from_plain(msg.get("args"))
            kwargs = plain.from_plain(msg.get("kwargs"))
        except plain.PlainError:
            args, kwargs = [], {}
        forbid = [p for p in msg.get("forbid") or [] if p in forbidden]
        if len(forbid) != len(msg.get("forbid") or []):
            status, value = "check error", "the call names a rule that was not resolved at start"
        else:
            # the arguments were just decoded: no other object shares them
            status, value = runner.call_function(ns, name, args, kwargs, float(msg.get("timeout") or 10),
                                                 watcher=watcher, forbid=forbid, fresh=True,
                                                 sent=[msg.get("args"), msg.get("kwargs")])
        if os.getpid() != me:
            os._exit(0)
        reply = {"op": "result"}
        if status == "forbidden":  # the broken rule, then what the call gave
            reply["forbidden"] = value["message"]
            status, value = value["then"]
        reply["status"] = status
        if status == "ok":
            reply["value"] = value
        else:
            reply["detail"] = value
        try:
            payload = json.dumps(reply, allow_nan=False, separators=(",", ":")).encode("utf-8")
            if len(payload) > MAX_FRAME - 1024:
                raise ValueError
        except (ValueError, TypeError):
            payload = json.dumps({"op": "result", "status": "wrong type",
                                  "detail": "the value is too large to send back"}).encode()
        try:
            send_frame(sock, "J", payload)
        except OSError:
            break
    os._exit(0)
