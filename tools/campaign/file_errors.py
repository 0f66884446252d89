"""Config and mission files with errors (the campaign's `config_error` and `mission_error` kinds).

Each mutation makes a file that is certainly invalid, so the one right answer is gliderd's refusal
before anything moves: exit status 2 and a message naming the file. Mutations: a key given twice,
an unknown key, a number replaced by NaN, by +-1e300 (outside every physical range) or by a word,
and a line of broken YAML. They act on `key: number` pairs in block lines and in flow mappings
alike (`{dive_depth: 30, ...}`).
"""
import random
import re

MUTATIONS = ["duplicate_key", "unknown_key", "nan", "huge", "word", "broken_yaml"]
_PAIR = re.compile(r"([A-Za-z_]\w*):[ \t]*(-?\d[\d.eE+-]*)(?=[ \t]*(?:[,}\]#]|$))", re.M)


def _pairs(text):
    """(key, value) matches outside comments."""
    out = []
    for m in _PAIR.finditer(text):
        line_start = text.rfind("\n", 0, m.start()) + 1
        if "#" in text[line_start:m.start()]:
            continue
        out.append(m)
    return out


def mutate(text, mutation, rng: random.Random):
    """The mutated text and a one-line description of what was changed."""
    if mutation == "broken_yaml":
        lines = text.split("\n")
        i = rng.randrange(len(lines) + 1)
        bad = rng.choice(["key: [unclosed", "\tkey_with_tab: 1", "key: {a: 1", "- - : :"])
        lines.insert(i, bad)
        return "\n".join(lines), f"line {i + 1} inserted: {bad!r}"
    pairs = _pairs(text)
    if not pairs:
        raise ValueError("no key: number pair to mutate")
    m = rng.choice(pairs)
    key, value = m.group(1), m.group(2)
    line_start = text.rfind("\n", 0, m.start()) + 1
    line_end = text.find("\n", m.end())
    line_end = len(text) if line_end < 0 else line_end
    line = text[line_start:line_end]
    in_block = line.strip().startswith(key + ":") and "{" not in line[: m.start() - line_start]
    where = f"{key} (line {text.count(chr(10), 0, m.start()) + 1})"
    if mutation in ("duplicate_key", "unknown_key"):
        new_key = key if mutation == "duplicate_key" else "zz_unknown_key"
        if in_block:
            indent = line[: len(line) - len(line.lstrip())]
            return (text[:line_end] + "\n" + indent + f"{new_key}: {value}" + text[line_end:],
                    f"{mutation}: {new_key} after {where}")
        return (text[: m.end()] + f", {new_key}: {value}" + text[m.end():], f"{mutation}: {new_key} after {where}")
    replacement = {"nan": ".nan", "huge": rng.choice(["1e300", "-1e300"]), "word": "abc"}[mutation]
    return (text[: m.start(2)] + replacement + text[m.end(2):], f"{mutation}: {where} {value} -> {replacement}")
