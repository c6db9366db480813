#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""check_retval.py - every function that returns a result code lists its codes.

    check_retval.py SOURCE_DIR
    check_retval.py --self-test SOURCE_DIR

The headers read are every *.h and *.hpp under firmware/, hal/, host_sim/
and tools/ of SOURCE_DIR (not tests/).  The codes are the names of the
FJA_ERR_LIST rows of firmware/common/fja_err.h.

A documented function is a doc comment (one that opens with slash-star-star,
but not the trailing slash-star-star-< kind) followed, after white space, by
a declaration up to its first ';' or '{' that has one of the shapes

    RET NAME(...)              a function or a static inline definition
    RET (*NAME)(...)           a function pointer: a struct member or a typedef

where RET is the return type without static, inline and extern.  A
preprocessor line after the comment (a macro) is not a function.

It is code-returning when RET is fja_err_t, or when RET is int and the
comment mentions fja_err, FJA_OK or FJA_ERR_.  A function returning a
count, a bool, a value or anything else is not.

Rules, for each code-returning function:

  1. its comment has at least one line "@retval WORD TEXT";
  2. on each of its @retval lines WORD, the first word after @retval,
     is one result: either
       - the name of a code of fja_err.h (FJA_OK, FJA_ERR_NULL, ...), or
       - a non-negative value, '0', '1', ..., or a relation on one, '>0'
         or '>=0' (a count, a length or a flag, for a function that
         returns one or a code; no code is above 0).
     One code per line: a list ("FJA_OK, FJA_ERR_NULL", "A / B"), a
     pattern ("FJA_ERR_*"), a name fja_err.h does not define or a
     negative number (a code: name it) fails.

Exit 0 when every rule holds; 1 with one line per failure, naming
file:line of the declaration and the function.

--self-test runs the check on a scratch tree (SOURCE_DIR's fja_err.h and
one header, SELF_TEST below) that breaks each rule once and keeps it
once, and exits 0 only when exactly the broken functions are named.
"""
import os
import re
import sys
import tempfile

DIRS = ("firmware", "hal", "host_sim", "tools")
ERR_H = os.path.join("firmware", "common", "fja_err.h")

DOC = re.compile(r"/\*\*(?!<)(.*?)\*/", re.S)
FN_PTR = re.compile(r"^(?:typedef\s+)?(?P<ret>[\w\s\*]+?)\(\s*\*\s*(?P<name>\w+)\s*\)\s*\(")
FN = re.compile(r"^(?P<ret>[\w\s\*]+?)\b(?P<name>\w+)\s*\(")
MENTIONS = re.compile(r"fja_err|FJA_OK|FJA_ERR_")
RETVAL = re.compile(r"@retval\s+(.*)")
NON_NEGATIVE = re.compile(r"^(>=?)?[0-9]+$")
QUALIFIERS = {"static", "inline", "extern"}


def codes(source_dir):
    """The names of fja_err.h's FJA_ERR_LIST rows."""
    with open(os.path.join(source_dir, ERR_H), encoding="utf-8") as f:
        text = f.read()
    names = set(re.findall(r"^\s*X\((FJA_\w+),\s*-?\d+,", text, re.M))
    if "FJA_OK" not in names or len(names) < 2:
        sys.exit(f"{ERR_H}: no FJA_ERR_LIST rows found")
    return names


def headers(source_dir):
    for top in DIRS:
        for root, dirs, files in os.walk(os.path.join(source_dir, top)):
            dirs.sort()
            for name in sorted(files):
                if name.endswith((".h", ".hpp")):
                    yield os.path.join(root, name)


def declaration(text, pos):
    """The declaration that starts at pos: (ret, name, line offset) or None."""
    m = re.compile(r"\s*").match(text, pos)
    start = m.end()
    if text.startswith("#", start):
        return None
    end = len(text)
    for stop in (";", "{"):
        i = text.find(stop, start)
        if i != -1:
            end = min(end, i)
    decl = " ".join(text[start:end].split())
    m = FN_PTR.match(decl) or FN.match(decl)
    if not m:
        return None
    ret = [w for w in m.group("ret").replace("*", " * ").split() if w not in QUALIFIERS]
    return " ".join(ret), m.group("name"), start


def retval_words(comment):
    """(first word, the rest) of each @retval line of comment."""
    out = []
    for line in comment.splitlines():
        m = RETVAL.search(line)
        if m:
            word, _, rest = m.group(1).strip().partition(" ")
            out.append((word, rest.strip()))
    return out


def word_ok(word, names):
    return word in names or NON_NEGATIVE.match(word) is not None


def check_file(path, rel, names):
    with open(path, encoding="utf-8") as f:
        text = f.read()
    failures = []
    checked = 0
    for m in DOC.finditer(text):
        decl = declaration(text, m.end())
        if decl is None:
            continue
        ret, name, start = decl
        comment = m.group(1)
        if not (ret == "fja_err_t" or (ret == "int" and MENTIONS.search(comment))):
            continue
        checked += 1
        line = text.count("\n", 0, start) + 1
        where = f"{rel}:{line}: {name}"
        words = retval_words(comment)
        if not words:
            failures.append(f"{where}: returns a result code but has no @retval line")
        for word, rest in words:
            if word.endswith((",", "*")) or rest.startswith(("/", ",")):
                failures.append(f"{where}: @retval {word!r}: one code per @retval line")
            elif not word_ok(word, names):
                failures.append(f"{where}: @retval {word!r} is not a code of {ERR_H}")
    return failures, checked


# One header of the self-test: a function per case; the names of those
# the check must report start with "bad_".
SELF_TEST = """\
/** Returns 0 or FJA_ERR_NULL. */
int bad_no_retval(int *p);
/**
 * Fine.
 * @retval FJA_OK done
 * @retval FJA_ERR_NULL p is NULL
 */
int good_listed(int *p);
/**
 * @retval FJA_OK done
 * @retval FJA_ERR_NO_SUCH_CODE never defined
 */
int bad_undefined(int *p);
/**
 * @retval FJA_OK, FJA_ERR_NULL as the other
 */
int bad_list(int *p);
/**
 * @retval FJA_OK / FJA_ERR_NULL as the other
 */
int bad_slash_list(int *p);
/**
 * @retval FJA_ERR_* any
 */
int bad_pattern(int *p);
/**
 * @retval -1 failed
 * @retval FJA_OK done
 */
int bad_number(int *p);
/**
 * @retval >0 the length
 * @retval FJA_ERR_RANGE no room
 */
int good_count(char *buf);
/** Typed: always code-returning. */
fja_err_t bad_typed(void);
typedef struct {
    /** The part's send; 0 or a fja_err_t. */
    int (*bad_member)(void *ctx);
} part_t;
/** The count of frames, FJA_ERR_ never: not a code (a size_t). */
size_t good_count_only(void);
/** Whether FJA_OK: a bool. */
bool good_bool(int rc);
/** A macro that mentions FJA_ERR_NULL. */
#define GOOD_MACRO(x) (x)
"""


def self_test(source_dir):
    names = codes(source_dir)
    with tempfile.TemporaryDirectory() as tmp:
        os.makedirs(os.path.join(tmp, "hal"))
        path = os.path.join(tmp, "hal", "cases.h")
        with open(path, "w", encoding="utf-8") as f:
            f.write(SELF_TEST)
        failures, _ = check_file(path, "hal/cases.h", names)
    named = {f.split(": ")[1] for f in failures}
    expected = set(re.findall(r"\b(bad_\w+)\)?\(", SELF_TEST))
    for f in failures:
        print(f)
    if named != expected:
        print(f"self-test: reported {sorted(named)}, expected {sorted(expected)}")
        return 1
    print(f"self-test: the {len(expected)} broken functions reported, the others not")
    return 0


def main(argv):
    if len(argv) == 3 and argv[1] == "--self-test":
        return self_test(argv[2])
    if len(argv) != 2:
        sys.exit(__doc__.split("\n\n")[1])
    source_dir = argv[1]
    names = codes(source_dir)
    failures, checked, files = [], 0, 0
    for path in headers(source_dir):
        files += 1
        f, n = check_file(path, os.path.relpath(path, source_dir), names)
        failures += f
        checked += n
    for f in failures:
        print(f)
    print(f"retval: {files} headers, {checked} code-returning functions, "
          f"{len(failures)} failures")
    if checked == 0:
        print("no code-returning function found (wrong SOURCE_DIR?)")
        return 1
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
