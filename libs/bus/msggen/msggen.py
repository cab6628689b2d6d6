#!/usr/bin/env python3
"""msggen: the plain C++ messages and both backends' converters, generated from idl/*.idl.

The IDL files are the one definition of every topic type (docs/BUS.md, "Where each definition
lives"). This script reads the subset of IDL 4 that wmr uses and writes, into OUT_DIR:

  wmr/bus/messages_gen.hpp   plain structs (wmr::bus), enums, field tables, MessageKind, dispatch
  fastdds_convert.hpp/.cpp   plain <-> fastddsgen types (wmr::msg), for the Fast DDS backend
  cyclonedds_convert.hpp/.cpp plain <-> idlc C types (wmr_msg_*), for the Cyclone DDS backend

  msggen.py OUT_DIR IDL...   (the IDL files in MessageKind order)

The subset: `module`, `enum`, `@final`/`@appendable` structs, one member per line as
`[@key] [@default(V)] TYPE NAME;  // comment`, with TYPE one of the IDL primitive types,
`string<N>`, `sequence<T, N>` (bounded only: every sample must fit a radio budget), or an enum or
struct defined before it. The topic type of `foo_bar.idl` is its struct `FooBar`; the file's
other structs and enums are its parts. Comments become the C++ documentation. Anything else is an
error naming the file and line.
"""

import os
import re
import sys

PRIMITIVES = {
    "boolean": ("bool", "false"),
    "octet": ("std::uint8_t", "0"),
    "char": ("char", "0"),
    "short": ("std::int16_t", "0"),
    "unsigned short": ("std::uint16_t", "0"),
    "long": ("std::int32_t", "0"),
    "unsigned long": ("std::uint32_t", "0"),
    "long long": ("std::int64_t", "0"),
    "unsigned long long": ("std::uint64_t", "0"),
    "float": ("float", "0.0F"),
    "double": ("double", "0.0"),
}


class IdlError(Exception):
    pass


TYPES = {}  # every enum and struct by name, as parsed so far


class Type:
    """kind: prim | string | enum | struct | seq."""

    def __init__(self, kind, name=None, bound=None, elem=None):
        self.kind, self.name, self.bound, self.elem = kind, name, bound, elem


class Member:
    def __init__(self, name, type_, key, default, doc, section):
        self.name, self.type, self.key, self.default = name, type_, key, default
        self.doc, self.section = doc, section


class Enum:
    def __init__(self, name, doc, module):
        self.name, self.doc, self.module, self.values = name, doc, module, []  # values: (IDL name, cpp name, text, doc)


class Struct:
    def __init__(self, name, doc, module):
        self.name, self.doc, self.module, self.members = name, doc, module, []
        self.topic = False
        self.file_doc = ""
        self.idl = ""


def camel(snake):
    return "".join(p[:1].upper() + p[1:] for p in snake.split("_"))


def upper_snake(camel_name):
    return re.sub(r"(?<!^)(?=[A-Z])", "_", camel_name).upper()


def parse(path, types, order):
    """Parses one IDL file into `types` (name -> Enum | Struct) and `order` (definition order)."""
    where = lambda n: "%s:%d" % (path, n)
    with open(path, encoding="utf-8") as f:
        lines = f.read().split("\n")
    modules = []
    file_doc = []
    pending_doc = []
    seen_code = False
    current = None  # Enum or Struct being read
    annotations = []
    section = ""
    topic_name = camel(os.path.splitext(os.path.basename(path))[0])
    topic = None
    for n, raw in enumerate(lines, 1):
        code, _, comment = raw.partition("//")
        code, comment = code.strip(), comment.strip()
        if not code:
            if comment:
                if current is not None:
                    section = comment if not section else section + " " + comment
                elif not seen_code:
                    file_doc.append(comment)
                else:
                    pending_doc.append(comment)
            continue
        seen_code = True
        m = re.fullmatch(r"module\s+(\w+)\s*\{", code)
        if m:
            if current is not None:
                raise IdlError(where(n) + ": a module inside a type")
            modules.append(m.group(1))
            pending_doc = []
            continue
        if code == "};":
            if current is not None:
                current = None
                section = ""
            elif modules:
                modules.pop()
            else:
                raise IdlError(where(n) + ": '};' closes nothing")
            continue
        if current is None:
            if re.fullmatch(r"@(final|appendable)", code):
                annotations.append(code)
                continue
            m = re.fullmatch(r"(enum|struct)\s+(\w+)\s*\{", code)
            if not m:
                raise IdlError(where(n) + ": expected 'module', 'enum NAME {', 'struct NAME {' or "
                               "'};', got '%s'" % code)
            if not modules:
                raise IdlError(where(n) + ": %s %s outside a module" % m.groups())
            name = m.group(2)
            if name in types:
                raise IdlError(where(n) + ": %s is defined twice" % name)
            doc = " ".join(pending_doc)
            pending_doc = []
            if m.group(1) == "enum":
                current = Enum(name, doc, list(modules))
                current.idl = path
            else:
                if annotations != ["@final"]:
                    raise IdlError(where(n) + ": struct %s must be @final (the wire layout is fixed "
                                   "for both vendors)" % name)
                current = Struct(name, doc, list(modules))
                current.idl = path
                if name == topic_name:
                    current.topic = True
                    current.file_doc = " ".join(file_doc)
                    topic = current
            annotations = []
            types[name] = current
            order.append(current)
            continue
        if isinstance(current, Enum):
            m = re.fullmatch(r"(\w+)\s*,?", code)
            if not m:
                raise IdlError(where(n) + ": expected an enumerator, got '%s'" % code)
            prefix = upper_snake(current.name) + "_"
            idl_name = m.group(1)
            if not idl_name.startswith(prefix):
                raise IdlError(where(n) + ": enumerator %s of %s must start with %s" %
                               (idl_name, current.name, prefix))
            rest = idl_name[len(prefix):]
            current.values.append((idl_name, "k" + camel(rest.lower()), rest.lower(), comment))
            continue
        m = re.fullmatch(r"((?:@\w+(?:\([^)]*\))?\s+)*)(.+?)\s+(\w+)\s*;", code)
        if not m:
            raise IdlError(where(n) + ": expected '[@key] TYPE NAME;', got '%s'" % code)
        ann, type_text, member = m.groups()
        key, default = False, None
        for a in re.findall(r"@(\w+)(?:\(([^)]*)\))?", ann):
            if a[0] == "key":
                key = True
            elif a[0] == "default":
                default = a[1].strip()
            else:
                raise IdlError(where(n) + ": annotation @%s is not supported (@key, @default)" % a[0])
        t = parse_type(type_text.strip(), types, where(n))
        if any(x.name == member for x in current.members):
            raise IdlError(where(n) + ": member %s twice in %s" % (member, current.name))
        current.members.append(Member(member, t, key, default, comment, section))
        section = ""
    if modules or current is not None:
        raise IdlError("%s: ends inside a module or type" % path)
    if topic is None:
        raise IdlError("%s: no struct %s (the topic type of a file is named after it)" %
                       (path, topic_name))


def parse_type(text, types, where):
    text = re.sub(r"\s+", " ", text)
    if text in PRIMITIVES:
        return Type("prim", text)
    m = re.fullmatch(r"string\s*<\s*(\d+)\s*>", text)
    if m:
        return Type("string", bound=int(m.group(1)))
    if text == "string":
        raise IdlError(where + ": unbounded string: give it a bound, string<N>")
    m = re.fullmatch(r"sequence\s*<\s*(.+?)\s*,\s*(\d+)\s*>", text)
    if m:
        elem = parse_type(m.group(1), types, where)
        if elem.kind == "seq":
            raise IdlError(where + ": a sequence of sequences is not supported")
        if elem.kind == "struct" and has_sequence(TYPES[elem.name]):
            raise IdlError(where + ": a sequence of %s, which holds a sequence, is not supported"
                           % elem.name)
        return Type("seq", bound=int(m.group(2)), elem=elem)
    if text.startswith("sequence"):
        raise IdlError(where + ": unbounded sequence: give it a bound, sequence<T, N>")
    if text in types:
        return Type("enum" if isinstance(types[text], Enum) else "struct", text)
    raise IdlError(where + ": unknown type '%s' (a primitive, string<N>, sequence<T, N>, or an enum "
                   "or struct defined before)" % text)


def has_sequence(s):
    """True when the struct holds a sequence, itself or in a member struct."""
    return any(m.type.kind == "seq" for m in s.members) or any(
        m.type.kind == "struct" and has_sequence(TYPES[m.type.name]) for m in s.members)


def cpp_type(t):
    if t.kind == "prim":
        return PRIMITIVES[t.name][0]
    if t.kind == "string":
        return "BoundedString<%d>" % t.bound
    if t.kind == "seq":
        return "std::vector<%s>" % cpp_type(t.elem)
    return t.name


def cpp_default(m):
    t = m.type
    if m.default is not None:
        if t.kind != "prim":
            raise IdlError("@default on %s: only primitive members" % m.name)
        return " = " + m.default
    if t.kind == "prim":
        return " = " + PRIMITIVES[t.name][1]
    if t.kind == "enum":
        return " = %s::%s" % (t.name, TYPES[t.name].values[0][1])
    return ""


def doc_line(text, indent=""):
    out, line = [], indent + "///"
    for word in text.split():
        if len(line) + 1 + len(word) > 100:
            out.append(line)
            line = indent + "///"
        line += " " + word
    out.append(line)
    return "\n".join(out)


# Both converters read an enum through its bits (the wire may hold any value).
GET_ENUM = [
    "/// An enum read as its bits: a value no enumerator names is data from the wire, and loading",
    "/// it as the enum type would be undefined behaviour (UBSan: invalid enum load).",
    "template <class GenEnum, class Plain>",
    "bool get_enum(const GenEnum& in, std::uint32_t count, Plain& out) noexcept {",
    '  static_assert(sizeof(GenEnum) == sizeof(std::uint32_t), "an enum of 4 bytes");',
    "  std::uint32_t raw = 0;", "  std::memcpy(&raw, &in, sizeof raw);",
    "  if (raw >= count) return false;", "  out = static_cast<Plain>(raw);", "  return true;",
    "}", ""]

HEADER = "// Generated by libs/bus/msggen/msggen.py from idl/*.idl: do not edit (docs/BUS.md).\n"


def gen_messages(order):
    topics = [s for s in order if isinstance(s, Struct) and s.topic]
    o = [HEADER, "#pragma once", "#include <cstddef>", "#include <cstdint>", "#include <stdexcept>",
         "#include <string_view>", "#include <tuple>", "#include <vector>", "",
         '#include "wmr/bus/bounded_string.hpp"', '#include "wmr/bus/reflection.hpp"', "",
         "namespace wmr::bus {", "",
         "/// True when every bounded sequence of `m` is within its IDL bound: always for types",
         "/// without sequences (strings are bounded by their type); overloads below for the others.",
         "template <class T>", "constexpr bool within_bounds(const T&) noexcept {", "  return true;",
         "}", "",
         "/// One value per topic type, for the type-erased backends (idl/ file order).",
         "enum class MessageKind : std::uint8_t {"]
    o += ["  k%s," % s.name for s in topics]
    o += ["};", ""]
    for t in order:
        if isinstance(t, Enum):
            if t.doc:
                o.append(doc_line(t.doc))
            o.append("/// IDL `wmr::msg::%s`, same order." % t.name)
            o.append("enum class %s : std::uint32_t {" % t.name)
            for i, (_, cpp, _, doc) in enumerate(t.values):
                o.append("  %s = %d,%s" % (cpp, i, ("  ///< " + doc) if doc else ""))
            o += ["};", "inline constexpr std::uint32_t k%sCount = %d;" % (t.name, len(t.values)),
                  "/// \"%s\", ...: the enumerator's name in lower case." % t.values[0][2],
                  "constexpr std::string_view to_string(%s v) noexcept {" % t.name,
                  "  switch (v) {"]
            for _, cpp, text, _ in t.values:
                o.append('    case %s::%s: return "%s";' % (t.name, cpp, text))
            o += ["  }", '  return "?";', "}", ""]
            continue
        s = t
        if s.topic:
            o.append(doc_line("`%s`. %s" % (os.path.basename(s.idl), s.file_doc)))
        elif s.doc:
            o.append(doc_line("IDL `wmr::msg::%s`. %s" % (s.name, s.doc)))
        o.append("struct %s {" % s.name)
        if s.topic:
            o.append("  static constexpr MessageKind kKind = MessageKind::k%s;" % s.name)
            o.append('  static constexpr std::string_view kTypeName = "%s";' %
                     "::".join(s.module + [s.name]))
        for m in s.members:
            if m.type.kind == "seq":
                o.append("  static constexpr std::size_t k%sMax = %d;  ///< bound of `%s`" %
                         (camel(m.name), m.type.bound, m.name))
        for m in s.members:
            if m.section:
                o.append("  // " + m.section)
            doc = ("key; " if m.key else "") + m.doc
            o.append("  %s %s%s;%s" % (cpp_type(m.type), m.name, cpp_default(m),
                                       ("  ///< " + doc) if doc else ""))
        o.append("  friend bool operator==(const %s&, const %s&) = default;" % (s.name, s.name))
        o += ["};", ""]
        o.append("constexpr auto fields_of(const %s*) {" % s.name)
        o.append("  using T = %s;" % s.name)
        o.append("  return std::tuple{" + ",\n                    ".join(
            'field("%s", &T::%s)' % (m.name, m.name) for m in s.members) + "};")
        o += ["}", ""]
        if has_sequence(s):
            o.append("/// True when every sequence of `m` is within its IDL bound.")
            o.append("inline bool within_bounds(const %s& m) noexcept {" % s.name)
            checks = []
            for m in s.members:
                if m.type.kind == "seq":
                    checks.append("m.%s.size() <= %s::k%sMax" % (m.name, s.name, camel(m.name)))
                elif m.type.kind == "struct" and has_sequence(TYPES[m.type.name]):
                    checks.append("within_bounds(m.%s)" % m.name)
            o.append("  return " + " && ".join(checks) + ";")
            o += ["}", ""]
    o += ["/// Every topic type, in MessageKind order.",
          "using AllMessages = std::tuple<%s>;" % ", ".join(s.name for s in topics), "",
          "/// The IDL type name of a kind, e.g. \"wmr::msg::WheelCommand\".",
          "constexpr std::string_view type_name(MessageKind kind) noexcept {", "  switch (kind) {"]
    o += ["    case MessageKind::k%s: return %s::kTypeName;" % (s.name, s.name) for s in topics]
    o += ["  }", '  return "?";', "}", "",
          "/// Calls f.template operator()<T>() with the message type T of `kind` (the backends build",
          "/// their typed endpoints with it, the recorder its typed readers).",
          "template <class F>", "auto dispatch(MessageKind kind, F&& f) {", "  switch (kind) {"]
    o += ["    case MessageKind::k%s: return f.template operator()<%s>();" % (s.name, s.name)
          for s in topics]
    o += ["  }", '  throw std::invalid_argument("unknown message kind");', "}", "",
          "}  // namespace wmr::bus", ""]
    return "\n".join(o)


# ---- the backends: one walk over the members, two spellings ----


def fast_name(t):
    """fastddsgen's C++ class or enum of an IDL type: `wmr::msg::Pose` (accessors `f(v)`, `f()`)."""
    return "::".join(t.module + [t.name])


def c_name(t):
    """idlc's C struct or enum of an IDL type: `wmr_msg_Pose` (plain members, char[N + 1])."""
    return "_".join(t.module + [t.name])


class FastSide:
    """fastddsgen's C++ classes: a member is its accessor `f()` (a reference when writing),
    sequences are std::vector."""
    acc = "()"
    name = staticmethod(fast_name)

    @staticmethod
    def seq_target(a, b, path, member):
        """(where the elements go, lines before the loop, lines after it)."""
        return b, ["%s.resize(%s.size());" % (b, a)], []

    @staticmethod
    def seq_source(a, bound):
        """(its length, its element i, the line refusing a sequence that breaks its bound)."""
        return ("%s.size()" % a, "%s[i]" % a, "if (%s.size() > %d) return false;" % (a, bound))


class CycloneSide:
    """idlc's C structs: plain members, `char[N + 1]` strings, dds_sequence_t sequences that
    point at the writer's Scratch (one vector per sequence, nested structs flattened)."""
    acc = ""
    name = staticmethod(c_name)

    @staticmethod
    def seq_target(a, b, path, member):
        if path is None:
            raise IdlError("a sequence inside a sequence element is not supported")
        sm = "s." + "_".join(path + [member])
        return sm, ["%s.resize(%s.size());" % (sm, a)], ["point_at(%s, %s);" % (b, sm)]

    @staticmethod
    def seq_source(a, bound):
        return ("%s._length" % a, "%s._buffer[i]" % a,
                "if (%s._length > %d || (%s._length > 0 && %s._buffer == nullptr)) return false;"
                % (a, bound, a, a))


def put_value(t, a, b, side):
    """One plain value `a` into the generated `b`."""
    if t.kind == "string":
        return "put(%s, %s);" % (a, b)
    if t.kind == "enum":
        return "%s = static_cast<%s>(%s);" % (b, side.name(TYPES[t.name]), a)
    return "%s = %s;" % (b, a)


def get_value(t, a, b):
    """One generated value `a` into the plain `b` (false for an enum value out of range)."""
    if t.kind == "string":
        return "get(%s, %s);" % (a, b)
    if t.kind == "enum":
        return "if (!get_enum(%s, k%sCount, %s)) return false;" % (a, t.name, b)
    return "%s = %s;" % (b, a)


def write(members, src, dst, o, ind, side, path):
    """plain -> generated: src is the plain prefix ('in.a.'), dst the generated one ('out.a.');
    path names the Scratch vectors of the sequences (None inside a sequence element)."""
    for m in members:
        t, a, b = m.type, src + m.name, dst + m.name + side.acc
        sub = None if path is None else path + [m.name]
        if t.kind == "struct":
            write(TYPES[t.name].members, a + ".", b + ".", o, ind, side, sub)
        elif t.kind != "seq":
            o.append(ind + put_value(t, a, b, side))
        else:
            target, before, after = side.seq_target(a, b, path, m.name)
            o += [ind + line for line in before]
            o.append(ind + "for (std::size_t i = 0; i < %s.size(); ++i) {" % a)
            if t.elem.kind == "struct":
                write(TYPES[t.elem.name].members, a + "[i].", target + "[i].", o, ind + "  ",
                      side, None)
            else:
                o.append(ind + "  " + put_value(t.elem, a + "[i]", target + "[i]", side))
            o.append(ind + "}")
            o += [ind + line for line in after]


def read(members, src, dst, o, ind, side):
    """generated -> plain: src is the generated prefix ('in.a.'), dst the plain one ('out.a.')."""
    for m in members:
        t, a, b = m.type, src + m.name + side.acc, dst + m.name
        if t.kind == "struct":
            read(TYPES[t.name].members, a + ".", b + ".", o, ind, side)
        elif t.kind != "seq":
            o.append(ind + get_value(t, a, b))
        else:
            length, elem, check = side.seq_source(a, t.bound)
            o += [ind + check, ind + "%s.resize(%s);" % (b, length),
                  ind + "for (std::size_t i = 0; i < %s.size(); ++i) {" % b]
            if t.elem.kind == "struct":
                read(TYPES[t.elem.name].members, elem + ".", b + "[i].", o, ind + "  ", side)
            else:
                o.append(ind + "  " + get_value(t.elem, elem, b + "[i]"))
            o.append(ind + "}")


def c_elem_type(e):
    if e.kind == "prim":
        return PRIMITIVES[e.name][0]
    if e.kind == "enum":
        return c_name(TYPES[e.name])
    if e.kind == "struct":
        return c_name(TYPES[e.name])
    raise IdlError("a sequence of strings is not supported by the Cyclone converter")


def scratch_members(members, path, out):
    """(scratch member name, C element type) for every sequence, nested structs flattened."""
    for m in members:
        if m.type.kind == "seq":
            out.append(("_".join(path + [m.name]), c_elem_type(m.type.elem)))
        elif m.type.kind == "struct":
            scratch_members(TYPES[m.type.name].members, path + [m.name], out)
    return out


def converters(s, to_signature, from_signature, side, o):
    """The pair of converters of topic type s for one backend."""
    o.append(to_signature)
    if has_sequence(s):
        o.append("  if (!within_bounds(in)) return false;")
    body = []
    write(s.members, "in.", "out.", body, "  ", side, [])
    wrap(body, s, o)
    o += ["}", from_signature]
    body = []
    read(s.members, "in.", "out.", body, "  ", side)
    wrap(body, s, o)
    o += ["}", ""]


def wrap(body, s, o):
    """A converter body: sequences may allocate, so those converters catch bad_alloc."""
    if has_sequence(s):
        o.append("  try {")
        o += ["  " + line for line in body]
        o += ["  } catch (const std::exception&) {  // bad_alloc", "    return false;", "  }"]
    else:
        o += body
    o.append("  return true;")


def gen_fastdds(order, idl_files):
    topics = [s for s in order if isinstance(s, Struct) and s.topic]
    h = [HEADER, "#pragma once",
         "/// Conversion between the bus's plain structs (wmr::bus) and the types fastddsgen makes",
         "/// from idl/ (wmr::msg). Internal to the Fast DDS backend; tested by test_fastdds.cpp.",
         "/// to_fastdds returns false when a sequence exceeds its IDL bound (or memory ran out);",
         "/// from_fastdds returns false for an enum value out of range.", ""]
    h += ['#include "%sPubSubTypes.h"' % os.path.splitext(os.path.basename(f))[0] for f in idl_files]
    h += ['#include "wmr/bus/messages.hpp"', "", "namespace wmr::bus::fastdds {", "",
          "/// The generated type and its TopicDataType for each plain struct.",
          "template <class T>", "struct Types;"]
    for s in topics:
        g = fast_name(s)
        h += ["template <>", "struct Types<%s> {" % s.name, "  using Gen = %s;" % g,
              "  using PubSub = %sPubSubType;" % g, "};"]
    h.append("")
    for s in topics:
        h.append("bool to_fastdds(const %s& in, %s& out) noexcept;" % (s.name, fast_name(s)))
        h.append("bool from_fastdds(const %s& in, %s& out) noexcept;" % (fast_name(s), s.name))
    h += ["", "}  // namespace wmr::bus::fastdds", ""]
    c = [HEADER, '#include "fastdds_convert.hpp"', "", "#include <cstring>", "#include <exception>",
         "", "namespace wmr::bus::fastdds {", "", "namespace {", "",
         "template <std::size_t N, std::size_t M>",
         "void put(const BoundedString<N>& in, eprosima::fastrtps::fixed_string<M>& out) noexcept {",
         '  static_assert(N == M, "IDL string bound and plain bound differ");',
         "  // Not assign(ptr, n): it does not write the terminating NUL, so a shorter string written",
         "  // over a longer one in a reused sample went out with the old tail. `in` is NUL-terminated;",
         "  // operator= copies up to the NUL and sets the length.",
         "  out = in.c_str();", "}", "",
         "template <std::size_t N, std::size_t M>",
         "void get(const eprosima::fastrtps::fixed_string<M>& in, BoundedString<N>& out) noexcept {",
         '  static_assert(N == M, "IDL string bound and plain bound differ");',
         "  out.assign_truncated(std::string_view(in.c_str(), ::strnlen(in.c_str(), M)));", "}", "",
         *GET_ENUM,
         "}  // namespace", ""]
    for s in topics:
        converters(s, "bool to_fastdds(const %s& in, %s& out) noexcept {" % (s.name, fast_name(s)),
                   "bool from_fastdds(const %s& in, %s& out) noexcept {" % (fast_name(s), s.name),
                   FastSide, c)
    c += ["}  // namespace wmr::bus::fastdds", ""]
    return "\n".join(h), "\n".join(c)


def gen_cyclonedds(order, idl_files):
    topics = [s for s in order if isinstance(s, Struct) and s.topic]
    h = [HEADER, "#pragma once",
         "/// Conversion between the bus's plain structs (wmr::bus) and the C types idlc makes from",
         "/// idl/ (wmr_msg_*). Internal to the Cyclone DDS backend; tested by test_cyclonedds.cpp.",
         "/// Writing a type with sequences points the C sequences at a Scratch owned by the writer",
         "/// (no allocation once it has grown): keep both until the sample is written. to_cyclonedds",
         "/// returns false when a sequence exceeds its bound; from_cyclonedds returns false for an",
         "/// enum value out of range or a sequence longer than its bound.", "",
         "#include <vector>", ""]
    h += ['#include "%s.h"' % os.path.splitext(os.path.basename(f))[0] for f in idl_files]
    h += ['#include "wmr/bus/messages.hpp"', "", "namespace wmr::bus::cyclonedds {", "",
          "/// Storage a writer keeps for the sequences of one sample; empty for types without.",
          "template <class T>", "struct Scratch {};"]
    for s in topics:
        sm = scratch_members(s.members, [], [])
        if sm:
            h += ["template <>", "struct Scratch<%s> {" % s.name]
            h += ["  std::vector<%s> %s;" % (t, n) for n, t in sm]
            h.append("};")
    h += ["", "/// The generated C type and its topic descriptor for each plain struct.",
          "template <class T>", "struct Types;"]
    for s in topics:
        g = c_name(s)
        h += ["template <>", "struct Types<%s> {" % s.name, "  using Gen = %s;" % g,
              "  static const dds_topic_descriptor_t* descriptor() { return &%s_desc; }" % g, "};"]
    h.append("")
    for s in topics:
        g = c_name(s)
        h.append("bool to_cyclonedds(const %s& in, %s& out, Scratch<%s>& s) noexcept;" %
                 (s.name, g, s.name))
        h.append("bool from_cyclonedds(const %s& in, %s& out) noexcept;" % (g, s.name))
    h += ["", "}  // namespace wmr::bus::cyclonedds", ""]
    c = [HEADER, '#include "cyclonedds_convert.hpp"', "", "#include <cstring>",
         "#include <exception>", "", "namespace wmr::bus::cyclonedds {", "", "namespace {", "",
         "template <std::size_t N, std::size_t M>",
         "void put(const BoundedString<N>& in, char (&out)[M]) noexcept {",
         '  static_assert(M == N + 1, "IDL string bound and plain bound differ");',
         "  std::memcpy(out, in.c_str(), N + 1);  // NUL-terminated and zero-filled", "}", "",
         "template <std::size_t N, std::size_t M>",
         "void get(const char (&in)[M], BoundedString<N>& out) noexcept {",
         '  static_assert(M == N + 1, "IDL string bound and plain bound differ");',
         "  out.assign_truncated(std::string_view(in, ::strnlen(in, N)));", "}", "",
         *GET_ENUM,
         "template <class Seq, class Vec>", "void point_at(Seq& seq, Vec& v) noexcept {",
         "  seq._maximum = static_cast<std::uint32_t>(v.size());",
         "  seq._length = static_cast<std::uint32_t>(v.size());",
         "  seq._buffer = v.empty() ? nullptr : v.data();", "  seq._release = false;", "}", "",
         "}  // namespace", ""]
    for s in topics:
        g = c_name(s)
        uses_s = bool(scratch_members(s.members, [], []))
        converters(s, "bool to_cyclonedds(const %s& in, %s& out, Scratch<%s>&%s) noexcept {"
                   % (s.name, g, s.name, " s" if uses_s else ""),
                   "bool from_cyclonedds(const %s& in, %s& out) noexcept {" % (g, s.name),
                   CycloneSide, c)
    c += ["}  // namespace wmr::bus::cyclonedds", ""]
    return "\n".join(h), "\n".join(c)


def gen_schemas(order, idl_files):
    """The omgidl schema of every topic type (MCAP, the Foxglove bridge): its IDL file's text,
    which must be self-contained: parse() refuses preprocessor lines, and here a type of another
    file is refused (fastddsgen would need an #include for it too)."""
    for t in order:
        for m in getattr(t, "members", []):
            ref = m.type.elem if m.type.kind == "seq" else m.type
            if ref.kind in ("struct", "enum") and TYPES[ref.name].idl != t.idl:
                raise IdlError("%s: %s.%s uses %s of %s: define it in this file (an omgidl "
                               "schema is one self-contained file)" %
                               (t.idl, t.name, m.name, ref.name, TYPES[ref.name].idl))
    cases = []
    for path in idl_files:
        with open(path, encoding="utf-8") as f:
            text = f.read()
        if ")wmr_idl\"" in text:
            raise IdlError(path + ": contains the raw-string delimiter )wmr_idl\"")
        kind = "k" + camel(os.path.splitext(os.path.basename(path))[0])
        cases.append('    case MessageKind::%s:\n      return R"wmr_idl(%s)wmr_idl";' % (kind, text))
    return (
        "// Generated by libs/bus/msggen/msggen.py from idl/: do not edit.\n"
        '#include "wmr/bus/schema.hpp"\n\n'
        "namespace wmr::bus {\n\n"
        "std::string_view idl_schema(MessageKind kind) noexcept {\n"
        "  switch (kind) {\n" + "\n".join(cases) + "\n  }\n  return {};\n}\n\n"
        "}  // namespace wmr::bus\n"
    )


def write_if_changed(path, text):
    """Leaves an unchanged file alone, so that nothing recompiles for nothing."""
    os.makedirs(os.path.dirname(path), exist_ok=True)
    try:
        with open(path, encoding="utf-8") as f:
            if f.read() == text:
                return
    except FileNotFoundError:
        pass
    with open(path, "w", encoding="utf-8") as f:
        f.write(text)


def main(argv):
    if len(argv) < 3:
        sys.exit("usage: msggen.py OUT_DIR IDL...")
    out_dir, idl_files = argv[1], argv[2:]
    order = []
    try:
        for path in idl_files:
            parse(path, TYPES, order)
        messages = gen_messages(order)
        fast_h, fast_c = gen_fastdds(order, idl_files)
        cyc_h, cyc_c = gen_cyclonedds(order, idl_files)
        schemas = gen_schemas(order, idl_files)
    except IdlError as e:
        sys.exit("msggen: " + str(e))
    except OSError as e:
        sys.exit("msggen: %s" % e)
    write_if_changed(os.path.join(out_dir, "wmr", "bus", "messages_gen.hpp"), messages)
    write_if_changed(os.path.join(out_dir, "wmr", "bus", "schemas_gen.cpp"), schemas)
    write_if_changed(os.path.join(out_dir, "fastdds", "fastdds_convert.hpp"), fast_h)
    write_if_changed(os.path.join(out_dir, "fastdds", "fastdds_convert.cpp"), fast_c)
    write_if_changed(os.path.join(out_dir, "cyclonedds", "cyclonedds_convert.hpp"), cyc_h)
    write_if_changed(os.path.join(out_dir, "cyclonedds", "cyclonedds_convert.cpp"), cyc_c)


if __name__ == "__main__":
    main(sys.argv)
