#!/usr/bin/env python3
"""Checks the naming convention of cmpcc's C++ code (docs/architecture.md, "Names").

  types                      CamelCase
  functions and methods      camelCase (checked where declared in a header)
  variables and fields       snake_case; private members snake_case_
  constants                  kCamelCase (constexpr and static const)
  enum class enumerators     snake_case; plain enums are named constants: kCamelCase
  spelling                   "initialize" (American), never "initialise"

A small scanner, not a C++ parser: comments and string literals are removed, then declarations
are matched at class scope and enum bodies are read. It runs over include/ and src/ and fails
(exit 1) with file:line and the rule for each name that breaks one. Usage:
  check_naming.py [ROOT] [--self-test]
"""
import pathlib
import re
import sys

SNAKE = re.compile(r"^[a-z][a-z0-9]*(_[a-z0-9]+)*$")
MEMBER = re.compile(r"^[a-z][a-z0-9]*(_[a-z0-9]+)*_?$")
CONSTANT = re.compile(r"^k[A-Z][A-Za-z0-9]*$")
TYPE = re.compile(r"^[A-Z][A-Za-z0-9]*$")
FUNCTION = re.compile(r"^[a-z][A-Za-z0-9]*$")
# Operators, constructors and the standard-library style hooks a type may need to provide.
FUNCTION_EXCEPTIONS = {"begin", "end", "size", "data", "operator", "swap", "hash", "push_back",
                       "clear", "empty"}
# Structs of the C library the code declares variables of (struct sigaction action;).
C_TYPES = {"sigaction", "stat", "timespec", "tm"}
# Mathematical symbols as in the papers and in HPIPM / OSQP (N, A, P, Z, PA_, Rbar_), alone or
# followed by snake_case words (L_reciprocal_diagonal_): at most two capitals and three small
# letters before the first underscore. Other names are words and follow the rules.
MATH_SYMBOL = re.compile(r"^[A-Z][A-Z]?[a-z]{0,3}[0-9]*(_[a-z0-9]+)*_?$")


def strip(text):
    """Removes comments, string and character literals, keeping line breaks."""
    out = []
    i, n = 0, len(text)
    while i < n:
        c = text[i]
        if text.startswith("//", i):
            j = text.find("\n", i)
            i = n if j < 0 else j
        elif text.startswith("/*", i):
            j = text.find("*/", i + 2)
            j = n if j < 0 else j + 2
            out.append("\n" * text.count("\n", i, j))
            i = j
        elif c == 'R' and text.startswith('R"', i):
            m = re.match(r'R"([^(]*)\(', text[i:])
            end = text.find(")" + m.group(1) + '"', i) if m else -1
            j = n if end < 0 else end + len(m.group(1)) + 2
            out.append('""' + "\n" * text.count("\n", i, j))
            i = j
        elif c in "\"'":
            j = i + 1
            while j < n and text[j] != c:
                j += 2 if text[j] == "\\" else 1
            out.append(c + c)
            i = j + 1
        else:
            out.append(c)
            i += 1
    return "".join(out)


def line_of(text, offset):
    return text.count("\n", 0, offset) + 1


def matching_brace(text, open_index):
    depth = 0
    for j in range(open_index, len(text)):
        if text[j] == "{":
            depth += 1
        elif text[j] == "}":
            depth -= 1
            if depth == 0:
                return j
    return len(text)


def check_enums(text, report):
    for m in re.finditer(r"\benum\s+(class\s+|struct\s+)?(\w+)\s*(:\s*[\w:]+\s*)?\{", text):
        scoped = m.group(1) is not None
        name = m.group(2)
        if not TYPE.match(name):
            report(m.start(2), name, "an enum type is CamelCase")
        body_start = m.end()
        body = text[body_start:matching_brace(text, m.end() - 1)]
        for e in re.finditer(r"(?:^|,)\s*(\w+)\s*(=[^,]*)?", body):
            enumerator = e.group(1)
            if scoped and not SNAKE.match(enumerator):
                report(body_start + e.start(1), enumerator, "an enum class enumerator is snake_case")
            if not scoped and not CONSTANT.match(enumerator):
                report(body_start + e.start(1), enumerator,
                       "a plain enum's enumerator is a named constant: kCamelCase")


DECLARATION = re.compile(
    r"^[ \t]*((?:static|constexpr|const|inline|mutable|std::\w+|[\w:<>,\*& ]|\[\])+?)"
    r"[ \t&\*]+(\w+)[ \t]*(\[[^\]]*\])?[ \t]*(=[^;]*|\{[^;]*\})?;", re.M)
FUNCTION_DECLARATION = re.compile(
    r"^[ \t]*(?:static |virtual |inline |constexpr |explicit |friend )*"
    r"[\w:<>,\*& ]+?[ \t&\*]+(~?\w+)[ \t]*\([^;{]*\)[ \t]*(?:const)?[ \t]*(?:noexcept)?"
    r"[ \t]*(?:override)?[ \t]*(?:;|\{|=)", re.M)


def class_bodies(text):
    """(start, end, access of its first part) for each class or struct body."""
    for m in re.finditer(r"\b(class|struct)\s+(\w+)[^;{(<>,]*\{", text):
        name = m.group(2)
        if name in C_TYPES:
            continue
        yield m.start(2), name, m.group(1), m.end(), matching_brace(text, m.end() - 1)


def depth_zero(body):
    """The parts of a class body at its own depth (nested braces blanked)."""
    out, depth = [], 0
    for c in body:
        if c == "{":
            depth += 1
            out.append(c if depth == 1 else " ")
        elif c == "}":
            out.append(c if depth == 1 else " ")
            depth -= 1
        elif depth == 0 or c == "\n":
            out.append(c)
        else:
            out.append(" ")
    return "".join(out)


def check_classes(text, report, is_header):
    for name_at, name, keyword, start, end in class_bodies(text):
        if not TYPE.match(name):
            report(name_at, name, "a type is CamelCase")
        body = depth_zero(text[start:end])
        private = keyword == "class"
        for part in re.split(r"(\b(?:public|private|protected)\s*:)", body):
            if re.match(r"\b(public|private|protected)\s*:", part):
                private = not part.startswith("public")
                continue
            offset = start + body.find(part)
            for d in DECLARATION.finditer(part):
                specifiers, member = d.group(1), d.group(2)
                if specifiers.strip() in ("return", "using", "typedef", "friend", "delete",
                                          "goto", "case", "throw") or "(" in d.group(0):
                    continue
                if re.match(r"\s*(enum|struct|class|union)\b", specifiers):
                    continue
                if MATH_SYMBOL.match(member):
                    continue
                if "operator" in specifiers:
                    continue
                at = offset + d.start(2)
                constant = re.search(r"\b(constexpr|static\s+const)\b", specifiers)
                if constant:
                    if not CONSTANT.match(member):
                        report(at, member, "a constant is kCamelCase")
                elif private and not member.endswith("_") and keyword == "class":
                    report(at, member, "a private member ends in _ (snake_case_)")
                elif not MEMBER.match(member):
                    report(at, member, "a field is snake_case")
            if not is_header:
                continue
            for f in FUNCTION_DECLARATION.finditer(part):
                function = f.group(1).lstrip("~")
                # A name ending in _ is a member in a constructor's member initializer list.
                if function == name or function in FUNCTION_EXCEPTIONS or function.endswith("_"):
                    continue
                if f.group(0).lstrip().startswith(("return", "using", "typedef")):
                    continue
                if not FUNCTION.match(function):
                    report(offset + f.start(1), function, "a function is camelCase")


def check_spelling(text, report):
    for m in re.finditer(r"\b\w*[Ii]nitialis\w*", text):
        report(m.start(), m.group(0), 'the spelling is "initialize"')


def check_file(path, root):
    raw = path.read_text(encoding="utf-8")
    text = strip(raw)
    problems = []

    def report(offset, name, rule):
        problems.append(f"{path.relative_to(root)}:{line_of(text, offset)}: '{name}': {rule}")

    check_enums(text, report)
    check_classes(text, report, path.suffix == ".hpp")
    check_spelling(text, report)
    return problems


SELF_TEST = """
enum class Good { ok, not_ok };
enum class Bad { kOk, notOk };
enum Plain : int { kAxisX = 0, axis_y };
struct Settings {
  double edge_tolerance = 1e-9;
  double edgeTolerance = 1e-9;
  static constexpr int kMax = 3;
  static constexpr int max_size = 3;
  void validate() const;
  void Validate() const;
};
class Solver {
 public:
  int iterations() const { return iterations_; }
 private:
  int iterations_ = 0;
  int count = 0;
  void initialise();
};
"""
SELF_TEST_EXPECTED = {"kOk", "notOk", "axis_y", "edgeTolerance", "max_size", "Validate", "count",
                      "initialise"}


def self_test():
    import tempfile
    with tempfile.TemporaryDirectory() as folder:
        path = pathlib.Path(folder) / "sample.hpp"
        path.write_text(SELF_TEST)
        found = {re.search(r"'(\w+)'", p).group(1) for p in check_file(path, pathlib.Path(folder))}
    if found != SELF_TEST_EXPECTED:
        print(f"check_naming self-test: found {sorted(found)}, expected "
              f"{sorted(SELF_TEST_EXPECTED)}")
        return 1
    print("check_naming self-test: every planted name found, no other")
    return 0


def main(argv):
    if "--self-test" in argv:
        return self_test()
    args = [a for a in argv[1:] if not a.startswith("--")]
    root = pathlib.Path(args[0] if args else pathlib.Path(__file__).resolve().parent.parent)
    files = sorted(p for folder in ("include", "src") for p in (root / folder).rglob("*")
                   if p.suffix in (".hpp", ".cpp"))
    problems = [problem for path in files for problem in check_file(path, root)]
    for problem in problems:
        print(problem)
    print(f"check_naming: {len(files)} files, {len(problems)} names off the convention")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
