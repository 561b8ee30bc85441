#!/usr/bin/env python3
"""The project's code rules, checked over the tree (run by ctest as CodeRules).

  tools/check-code-rules.py [ROOT]      check the tree at ROOT (default: this script's parent's
                                        parent); exit 1 listing each offence as `file:line: what`
  tools/check-code-rules.py --self-test build a small tree with one offence of each kind and a
                                        clean file, and check that exactly those are found

The rules:
  (a) a file in cuda/physics/ or cuda/core/ includes a project header outside cuda/ (project
      headers are the quoted includes; <...> system headers such as <cuda_runtime.h> are fine);
  (b) a file in host/reference/ includes anything from cuda/ or the engine (the reference shares
      no code with the engine);
  (c) a file in cuda/ includes the engine ("engine/..."), but for the interfaces the CUDA
      files implement, which hold no engine code (ENGINE_INTERFACES: the Backend, the bodies'
      surfaces it holds, the CUDA backend's factory, the device query); the engine hands them tuning and boundary data as
      plain structs through these;
  (d) a source file (.cpp .h .cu .cuh .hpp under cuda/ host/ render/ tests/) has more than 600
      lines;
  (e) a function has more than 80 lines, counted from the line of the `{` that opens its body to
      the line of the matching `}`, both included.

Functions are found by brace matching, heuristically: comments, string and character literals
(raw strings too) and preprocessor lines are blanked first; then a `{` met outside any function
body (at namespace or class scope) opens a function when what stands before it ends with `)`,
possibly followed by qualifiers (const, override, final, noexcept, mutable, &, &&, try, or a
trailing `-> T`), or ends a constructor's initializer list (`) : a_(x), b_{y}`). TEST(...),
TEST_F and TEST_P bodies are functions by this rule. Everything inside a function body, lambdas
included, counts toward that function. namespace, class, struct, union and enum bodies are
scopes, not functions; other braces there (`= {...}` initializers, `x{...}` member
initializers) are skipped.
"""

import os
import re
import sys
import tempfile

MAX_FILE_LINES = 600
MAX_FUNCTION_LINES = 80
SOURCE_DIRS = ("cuda", "host", "render", "tests")
SOURCE_EXTENSIONS = (".cpp", ".h", ".cu", ".cuh", ".hpp")

# ---------------------------------------------------------------------------------------------
# Reading a file: code with comments, literals and preprocessor lines blanked, and the includes.

RAW_STRING = re.compile(r'R"([^()\\ ]{0,16})\(')


def blank(text):
    """Returns (code, directives): code is text with every comment, string and character literal
    and preprocessor directive replaced by spaces (newlines kept, so line numbers hold); a string
    or character literal leaves its quotes. directives is a list of (line, directive text) with
    the directive's comments removed."""
    out = []
    directives = []
    i, n = 0, len(text)
    line = 1
    at_line_start = True

    def blank_span(start, end):
        """Blanks text[start:end] into out, keeping its newlines; returns end."""
        nonlocal line
        chunk = text[start:end]
        line += chunk.count("\n")
        out.append(re.sub(r"[^\n]", " ", chunk))
        return end

    while i < n:
        c = text[i]
        if c == "\n":
            out.append(c)
            line += 1
            i += 1
            at_line_start = True
            continue
        if at_line_start and c == "#":
            # A directive: up to the end of the line, with backslash continuations.
            start_line = line
            body = []
            while i < n and text[i] != "\n":
                k = comment_end(text, i)
                if k >= 0:
                    i = blank_span(i, k)
                    body.append(" ")
                elif text.startswith("\\\n", i):
                    i = blank_span(i, i + 2)
                else:
                    body.append(text[i])
                    i = blank_span(i, i + 1)
            directives.append((start_line, "".join(body)))
            continue
        if not c.isspace():
            at_line_start = False
        k = comment_end(text, i)
        if k >= 0:
            i = blank_span(i, k)
            continue
        m = RAW_STRING.match(text, i)
        if m and (i == 0 or not (text[i - 1].isalnum() or text[i - 1] == "_") or text[i - 1] in "uU8L"):
            end = ")" + m.group(1) + '"'
            k = text.find(end, m.end())
            out.append('""')
            i = blank_span(i + 2, n if k < 0 else k + len(end))
            continue
        if c in "\"'":
            # A digit separator (1'000'000) is not a character literal.
            if c == "'" and i > 0 and text[i - 1].isalnum():
                j = i - 1
                while j > 0 and (text[j - 1].isalnum() or text[j - 1] in "_."):
                    j -= 1
                if text[j].isdigit():
                    out.append(" ")
                    i += 1
                    continue
            j = i + 1
            while j < n and text[j] != c and text[j] != "\n":
                j += 2 if text[j] == "\\" else 1
            j = min(j, n)
            out.append(c)
            i = blank_span(i + 1, j)
            if i < n and text[i] == c:  # else it ran to the end of the line: left unclosed
                out.append(c)
                i += 1
            continue
        out.append(c)
        i += 1
    return "".join(out), directives


def comment_end(text, i):
    """Where the comment that starts at text[i] ends (its closing newline not included), or -1
    when none starts there."""
    if text.startswith("//", i):
        k = text.find("\n", i)
        return len(text) if k < 0 else k
    if text.startswith("/*", i):
        k = text.find("*/", i + 2)
        return len(text) if k < 0 else k + 2
    return -1


INCLUDE = re.compile(r'^\s*#\s*include\s*"([^"]+)"')


def quoted_includes(directives):
    for line, d in directives:
        m = INCLUDE.match(d)
        if m:
            yield line, m.group(1)


# ---------------------------------------------------------------------------------------------
# Functions

INIT_LIST = re.compile(r"\)\s*(?:const\s*|noexcept\s*)*:(?!:)")
SCOPE_WORDS = re.compile(r"\b(namespace|class|struct|union|enum|extern)\b")
TEST_MACROS = ("TEST", "TEST_F", "TEST_P", "TYPED_TEST", "TYPED_TEST_P")


TRAILING_QUALIFIER = re.compile(r"(?:\b(?:const|volatile|override|final|noexcept|mutable|try)|&&|&)\s*$")


def strip_qualifiers(p):
    while True:
        q = TRAILING_QUALIFIER.sub("", p).rstrip()
        if q == p:
            return p
        p = q


def is_function_head(prefix):
    p = strip_qualifiers(prefix.strip())
    if not p or p.endswith("="):
        return False
    if p.endswith(")"):
        return True
    # A trailing return type: `(...) -> T`.
    k = p.rfind("->")
    if k > 0 and strip_qualifiers(p[:k].rstrip()).endswith(")") and not re.search(r"[=;]", p[k:]):
        return True
    # A constructor's initializer list: `X(args) : a_(x), b_{y}`.
    return bool(INIT_LIST.search(p)) and (p.endswith(")") or p.endswith("}"))


def function_name(prefix):
    p = " ".join(prefix.split())
    p = re.sub(r"^(?:public|private|protected)\s*:\s*", "", p)
    k = p.find("(")
    head = p[:k].rstrip() if k >= 0 else p
    name = re.split(r"[\s*&]", head)[-1] if head else "?"
    if name in TEST_MACROS:
        depth, j = 0, k
        while j < len(p):
            depth += p[j] == "("
            depth -= p[j] == ")"
            if depth == 0:
                break
            j += 1
        return name + p[k:j + 1]
    return (name or "?") + "()"


def long_functions(code, limit=MAX_FUNCTION_LINES):
    """Yields (line of the function's first line, name, lines) for each function over limit."""
    stack = []  # each entry: "scope", "skip", or ("function", start line, head line, name)
    prefix = []  # the text since the last ; { } at the current non-function scope
    prefix_line = None
    line = 1
    for ch in code:
        if ch == "\n":
            line += 1
        in_function = any(isinstance(e, tuple) for e in stack)
        skipping = in_function or (stack and stack[-1] == "skip")
        if ch == "{":
            if skipping:
                stack.append("skip")
                continue
            text = "".join(prefix)
            if is_function_head(text):
                stack.append(("function", line, prefix_line or line, function_name(text)))
            elif SCOPE_WORDS.search(text) and not text.rstrip().endswith("="):
                # namespace / class / struct / union / extern "C" bodies are scopes; an enum's
                # list holds nothing to look at.
                stack.append("skip" if re.search(r"\benum\b", text) else "scope")
            else:
                stack.append("skip")  # an initializer
            if stack[-1] != "skip":
                prefix, prefix_line = [], None
            continue
        if ch == "}":
            if not stack:
                continue
            top = stack.pop()
            if isinstance(top, tuple):
                lines = line - top[1] + 1
                if lines > limit:
                    yield top[2], top[3], lines
                prefix, prefix_line = [], None
            elif top == "scope":
                prefix, prefix_line = [], None
            elif not any(isinstance(e, tuple) for e in stack) and not (stack and stack[-1] == "skip"):
                prefix.append("{}")  # an initializer: part of what stands before the next brace
            continue
        if skipping:
            continue
        if ch == ";":
            prefix, prefix_line = [], None
            continue
        if prefix_line is None and not ch.isspace():
            prefix_line = line
        prefix.append(ch)


# ---------------------------------------------------------------------------------------------
# The tree

def source_files(root):
    for top in SOURCE_DIRS:
        base = os.path.join(root, top)
        for dirpath, dirnames, filenames in os.walk(base):
            dirnames[:] = sorted(d for d in dirnames if not d.startswith("."))
            for f in sorted(filenames):
                if f.endswith(SOURCE_EXTENSIONS):
                    yield os.path.relpath(os.path.join(dirpath, f), root).replace(os.sep, "/")


def resolve(root, rel_file, include):
    """Where a quoted include lands, relative to root: beside the file, from the root, or from
    host/ (the include folders of the build); by its first folder when it lands nowhere."""
    for base in (os.path.dirname(rel_file), "", "host"):
        candidate = os.path.normpath(os.path.join(base, include)).replace(os.sep, "/")
        if not candidate.startswith("..") and os.path.isfile(os.path.join(root, candidate)):
            return candidate
    if include.startswith(("cuda/", "host/", "render/", "tests/")):
        return include
    if include.startswith(("engine/", "scene/", "reference/", "io/", "app/")):
        return "host/" + include
    return os.path.normpath(os.path.join(os.path.dirname(rel_file), include)).replace(os.sep, "/")


ENGINE_INTERFACES = ("engine/backend.h", "engine/body_surfaces.h", "engine/cuda_backend.h", "engine/device_query.h")


def include_offences(root, rel, directives):
    in_device_core = rel.startswith(("cuda/physics/", "cuda/core/"))
    in_cuda = rel.startswith("cuda/")
    in_reference = rel.startswith("host/reference/")
    for line, inc in quoted_includes(directives):
        target = resolve(root, rel, inc)
        engine = inc.startswith("engine/") or target.startswith("host/engine/")
        cuda = inc.startswith("cuda/") or target.startswith("cuda/")
        if in_device_core and not target.startswith("cuda/"):
            yield line, 'includes "%s" (%s), a project header outside cuda/ [rule a]' % (inc, target)
        if in_reference and (engine or cuda):
            yield line, 'includes "%s" (%s): the reference shares no code with the engine [rule b]' % (inc, target)
        if in_cuda and engine and inc not in ENGINE_INTERFACES:
            yield line, 'includes "%s" (%s): cuda/ must not include the engine [rule c]' % (inc, target)


def check_tree(root):
    """Returns (offences, files checked); an offence is (file, line, what)."""
    offences = []
    count = 0
    for rel in source_files(root):
        count += 1
        with open(os.path.join(root, rel), encoding="utf-8", errors="replace") as f:
            text = f.read()
        code, directives = blank(text)
        for line, what in include_offences(root, rel, directives):
            offences.append((rel, line, what))
        lines = text.count("\n") + (0 if text.endswith("\n") or not text else 1)
        if lines > MAX_FILE_LINES:
            offences.append((rel, 1, "%d lines (more than %d) [rule d]" % (lines, MAX_FILE_LINES)))
        for line, name, n in long_functions(code):
            offences.append((rel, line, "function %s has %d lines (more than %d) [rule e]" %
                             (name, n, MAX_FUNCTION_LINES)))
    return offences, count


def report(offences, count):
    for rel, line, what in offences:
        print("%s:%d: %s" % (rel, line, what))
    files = len({o[0] for o in offences})
    if offences:
        print("check-code-rules: %d offence%s in %d file%s (%d files checked)" %
              (len(offences), "" if len(offences) == 1 else "s", files, "" if files == 1 else "s", count))
    else:
        print("check-code-rules: ok (%d files checked)" % count)


# ---------------------------------------------------------------------------------------------
# --self-test

def function_of(name, body_lines, indent="  "):
    """A function whose `{` ... `}` span is body_lines + 2 lines."""
    return "void %s() {\n%s}\n" % (name, "".join("%sint v%d = %d;\n" % (indent, k, k) for k in range(body_lines)))


CLEAN = r'''// A clean file: every construct the heuristic must not take for a long function.
#include "cuda/core/vec3.cuh"
#include "host_device.cuh"  // beside it; "engine/backend.h" in a comment is no include
/* #include "engine/backend.h" */
#include <cuda_runtime.h>
#include <cub/cub.cuh>
#include <vector>
#define BRACE_MACRO(x) { x; }
/* a comment with a brace {
   that never closes in the code */
namespace outer {
namespace {
struct Table {
%(members)s
  int f() const { return 1; }
};
enum class Kind {
%(enumerators)s
};
const int kInit[] = {
%(initializers)s
};
class Widget : public Base<(1 > 0)> {
 public:
  Widget(int a) : a_(a), b_{a}, c_{} {
    const char* s = "}}} { \" {";
    const char c = '{';
    const char* raw = R"json({"a": [1, 2, {"b": "}"}]})json";
    const char* text = "#include \"engine/backend.h\" {";
    int big = 1'000'000;
  }
 private:
  int a_, b_, c_;
};
}  // namespace
%(exactly_80)s
void with_lambdas() {
  auto f = [](int x) {
    return x + 1;
  };
  struct Local { int g() { return 2; } };
  for (int k = 0; k < 3; ++k) { f(k); }
}
auto trailing(int x) -> int {
  return x;
}
}  // namespace outer
extern "C" {
int c_function(int x) noexcept {
  return x;
}
}
'''

BAD_FUNCTIONS = r'''#include <vector>
namespace {
%(long_function)s
struct S {
  int member(int x) const override {
%(member_body)s
    return x;
  }
};
TEST(Suite, LongTest) {
  auto helper = [](int x) {
%(lambda_body)s
    return x;
  };
}
}  // namespace
'''


def self_test():
    lines = lambda n, fmt: "".join(fmt % k for k in range(n))
    files = {
        "cuda/core/clean.cuh": CLEAN % {
            "members": lines(90, "  int m%d = 0;\n"),
            "enumerators": lines(90, "  e%d,\n"),
            "initializers": lines(90, "  %d,\n"),
            "exactly_80": function_of("exactly_80", 78),
        },
        "cuda/physics/bad_a.cuh": '#include "scene/scene.h"\n#include "cuda/core/vec3.cuh"\n#include <cstdint>\n',
        "host/reference/bad_b.cpp": '#include "reference/bad_b.h"\n#include "cuda/core/vec3.cuh"\n'
                                    '#include "engine/backend.h"\n',
        "host/reference/bad_b.h": "#pragma once\n",
        "cuda/bad_c.cu": '#include "cuda/core/vec3.cuh"\n#include "engine/cpu_backend.h"\n',
        "host/long_file.cpp": "".join("int x%d = 0;\n" % k for k in range(601)),
        "host/ok_file.cpp": "".join("int x%d = 0;\n" % k for k in range(600)),
        "tests/bad_e.cpp": BAD_FUNCTIONS % {
            "long_function": function_of("long_function", 79),
            "member_body": lines(80, "    int v%d = 0;\n"),
            "lambda_body": lines(80, "    int v%d = 0;\n"),
        },
        "render/bad_e_ctor.cpp": "Foo::Foo(int a)\n    : a_(a),\n      b_{a} {\n" + lines(80, "  int v%d = 0;\n") + "}\n",
    }
    expected = {
        ("cuda/physics/bad_a.cuh", 1, "rule a"),
        ("host/reference/bad_b.cpp", 2, "rule b"),
        ("host/reference/bad_b.cpp", 3, "rule b"),
        ("cuda/bad_c.cu", 2, "rule c"),
        ("host/long_file.cpp", 1, "rule d"),
        ("tests/bad_e.cpp", 3, "rule e"),   # long_function: 81 lines
        ("tests/bad_e.cpp", 86, "rule e"),   # S::member: 84 lines
        ("tests/bad_e.cpp", 171, "rule e"),  # TEST(Suite, LongTest): 86 lines, its lambda's included
        ("render/bad_e_ctor.cpp", 1, "rule e"),
    }
    with tempfile.TemporaryDirectory() as root:
        for rel, text in files.items():
            os.makedirs(os.path.dirname(os.path.join(root, rel)), exist_ok=True)
            with open(os.path.join(root, rel), "w") as f:
                f.write(text)
        os.makedirs(os.path.join(root, "host/engine"))
        offences, count = check_tree(root)
    found = {(rel, line, re.search(r"rule [a-e]", what).group(0)) for rel, line, what in offences}
    ok = True
    for o in sorted(expected - found):
        print("self-test: missed %s:%d (%s)" % o)
        ok = False
    for rel, line, what in offences:
        if (rel, line, re.search(r"rule [a-e]", what).group(0)) not in expected:
            print("self-test: false positive %s:%d: %s" % (rel, line, what))
            ok = False
    names = [what for _, _, what in offences if "rule e" in what]
    for want in ("long_function()", "member()", "TEST(Suite, LongTest)", "Foo()"):
        if not any(want in w for w in names):
            print("self-test: no rule e offence names %s: %s" % (want, names))
            ok = False
    print("check-code-rules --self-test: %s (%d offences found in %d files, %d expected)" %
          ("ok" if ok else "FAILED", len(offences), count, len(expected)))
    return 0 if ok else 1


def main(argv):
    if len(argv) > 1 and argv[1] == "--self-test":
        return self_test()
    if len(argv) > 1 and argv[1] in ("-h", "--help"):
        print(__doc__)
        return 0
    root = argv[1] if len(argv) > 1 else os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
    if not os.path.isdir(os.path.join(root, "cuda")) and not os.path.isdir(os.path.join(root, "host")):
        print("check-code-rules: %s has neither cuda/ nor host/" % root, file=sys.stderr)
        return 2
    offences, count = check_tree(root)
    report(offences, count)
    return 1 if offences else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
