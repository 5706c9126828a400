"""A minimal Streamlit client over its own WebSocket protocol (no browser).

It sends the protobuf ``BackMsg`` a browser tab sends to run a page (with widget states
and a query string) and reads the ``ForwardMsg`` stream until the script finishes, keeping
the sliders, metrics and errors it saw. Used by the load benchmark and the proxy test.
"""

from __future__ import annotations

import time

from streamlit.proto.BackMsg_pb2 import BackMsg
from streamlit.proto.ForwardMsg_pb2 import ForwardMsg


async def run_script(ws, state) -> tuple[float, dict, list[str]]:
    """Send one rerun request; wait for the script to finish; return time, elements, errors.

    ``state`` is a ``BackMsg().rerun_script`` (page name, query string, widget states).
    The elements are sliders (by label: the proto, with its id) and metrics (label: body).
    """
    msg = BackMsg()
    msg.rerun_script.CopyFrom(state)
    start = time.perf_counter()
    await ws.send(msg.SerializeToString())
    found: dict[str, object] = {}
    errors: list[str] = []
    while True:
        fm = ForwardMsg()
        fm.ParseFromString(await ws.recv())
        kind = fm.WhichOneof("type")
        if kind == "delta" and fm.delta.WhichOneof("type") == "new_element":
            el = fm.delta.new_element
            which = el.WhichOneof("type")
            if which == "slider":
                found[el.slider.label] = el.slider
            elif which == "checkbox":  # a checkbox or a toggle
                found[el.checkbox.label] = el.checkbox
            elif which == "metric":
                found[el.metric.label] = el.metric.body
            elif which == "exception":
                errors.append(f"exception: {el.exception.message}")
            elif which == "alert" and el.alert.format == el.alert.ERROR:
                errors.append(f"error: {el.alert.body}")
        elif kind == "page_not_found":
            errors.append("page not found")
        elif kind == "script_finished":
            if fm.script_finished == ForwardMsg.FINISHED_EARLY_FOR_RERUN:
                continue  # the server reruns at once (e.g. leaving legacy multipage mode)
            if fm.script_finished == ForwardMsg.FINISHED_WITH_COMPILE_ERROR:
                errors.append("script compile error")
            return time.perf_counter() - start, found, errors
