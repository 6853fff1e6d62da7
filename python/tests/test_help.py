"""help(certnav) shows the API, each piece with its docstring, and nothing the package merely imports."""
import inspect
import pydoc
import re

import certnav


def sections(text: str) -> dict:
    """pydoc's plain text by section (NAME, DESCRIPTION, CLASSES, FUNCTIONS, DATA, VERSION, FILE)."""
    out, name = {}, None
    for line in text.splitlines():
        if re.fullmatch(r"[A-Z][A-Z ]+", line):
            name = line
            out[name] = []
        elif name:
            out[name].append(line)
    return out


def test_help_lists_the_api_and_no_imports():
    parts = sections(pydoc.render_doc(certnav, renderer=pydoc.plaintext))
    data = {m.group(1) for line in parts["DATA"] if (m := re.match(r"    (\w+) = ", line))}
    functions = {m.group(1) for line in parts["FUNCTIONS"] if (m := re.match(r"    (\w+)\(", line))}
    classes = {m.group(1) for line in parts["CLASSES"] if (m := re.match(r"    class (\w+)", line))}
    assert data == {"LAWS", "METHODS", "PLANNERS", "__all__"}  # (no Callable, Optional, Path, ...)
    assert functions | classes | data | {"__version__"} == set(certnav.__all__) | {"__all__"}
    assert parts["VERSION"][0].strip() == certnav.__version__
    assert "simulate" in "\n".join(parts["DESCRIPTION"])


def test_every_public_object_and_member_has_a_docstring():
    missing = []
    for name in certnav.__all__:
        value = getattr(certnav, name)
        if not (inspect.isclass(value) or inspect.isroutine(value)):
            continue
        if not (value.__doc__ or "").strip():
            missing.append(name)
        if inspect.isclass(value):
            for member, attribute in vars(value).items():
                if member.startswith("_") and member not in ("__len__", "__bool__"):
                    continue
                if callable(attribute) or isinstance(attribute, property) or type(attribute).__name__ == "property":
                    if not (getattr(attribute, "__doc__", None) or "").strip():
                        missing.append(f"{name}.{member}")
    assert not missing, missing
