// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// NRRD (.nrrd, and .nhdr with a detached data file) through teem's nrrdLoad. teem allocates the
// array from "sizes:" before it reads a byte of data, so the text header is parsed and checked
// here (sizes, type, encoding, data length) and teem only sees files that passed.
#ifndef CGAL_LABELED_DUAL_CONTOURING_IO_INTERNAL_READ_NRRD_H
#define CGAL_LABELED_DUAL_CONTOURING_IO_INTERNAL_READ_NRRD_H

#include <CGAL/Labeled_dual_contouring/IO/internal/read_common.h>

#ifdef LDC_HAS_TEEM
#include <teem/nrrd.h>
#endif

#include <initializer_list>
#include <map>
#include <string>

namespace CGAL {
namespace Labeled_dual_contouring {
namespace IO {
namespace internal {

inline Voxel_type nrrd_voxel_type(std::string name)
{
  name = lower(trim(name));
  static const std::map<std::string, Voxel_type> types = {
    {"signed char", {'i', 1}}, {"int8", {'i', 1}}, {"int8_t", {'i', 1}},
    {"uchar", {'u', 1}}, {"unsigned char", {'u', 1}}, {"uint8", {'u', 1}}, {"uint8_t", {'u', 1}},
    {"short", {'i', 2}}, {"short int", {'i', 2}}, {"signed short", {'i', 2}},
    {"signed short int", {'i', 2}}, {"int16", {'i', 2}}, {"int16_t", {'i', 2}},
    {"ushort", {'u', 2}}, {"unsigned short", {'u', 2}}, {"unsigned short int", {'u', 2}},
    {"uint16", {'u', 2}}, {"uint16_t", {'u', 2}},
    {"int", {'i', 4}}, {"signed int", {'i', 4}}, {"int32", {'i', 4}}, {"int32_t", {'i', 4}},
    {"uint", {'u', 4}}, {"unsigned int", {'u', 4}}, {"uint32", {'u', 4}}, {"uint32_t", {'u', 4}},
    {"longlong", {'i', 8}}, {"long long", {'i', 8}}, {"long long int", {'i', 8}},
    {"signed long long", {'i', 8}}, {"signed long long int", {'i', 8}}, {"int64", {'i', 8}},
    {"int64_t", {'i', 8}},
    {"ulonglong", {'u', 8}}, {"unsigned long long", {'u', 8}}, {"unsigned long long int", {'u', 8}},
    {"uint64", {'u', 8}}, {"uint64_t", {'u', 8}},
    {"float", {'f', 4}}, {"double", {'f', 8}}};
  const auto it = types.find(name);
  return it == types.end() ? Voxel_type() : it->second;
}

/// "(a,b,c)" -> {a,b,c}; "none" -> empty with `none` set.
inline bool parse_nrrd_vector(const std::string& text, std::vector<double>& v, bool& none)
{
  const std::string s = trim(text);
  v.clear();
  none = s == "none";
  if(none) return true;
  if(s.size() < 2 || s.front() != '(' || s.back() != ')') return false;
  std::string item;
  std::istringstream in(s.substr(1, s.size() - 2));
  while(std::getline(in, item, ',')) {
    double x;
    if(!parse_double(item, x)) return false;
    v.push_back(x);
  }
  return !v.empty();
}

/// Splits "(1,0,0) (0,1,0) none" into its vectors.
inline std::vector<std::string> split_nrrd_vectors(const std::string& text)
{
  std::vector<std::string> out;
  std::string cur;
  int depth = 0;
  for(char ch : text) {
    if(ch == '(') ++depth;
    if(ch == ')') --depth;
    if(depth == 0 && (ch == ' ' || ch == '\t')) {
      if(!cur.empty()) out.push_back(cur);
      cur.clear();
    } else {
      cur += ch;
    }
  }
  if(!cur.empty()) out.push_back(cur);
  return out;
}

inline bool is_one_of(const std::string& s, std::initializer_list<const char*> names)
{
  for(const char* n : names)
    if(s == n) return true;
  return false;
}

// The field names of NRRD0005 (after the old spellings are mapped), as teem knows them.
inline bool is_nrrd_field(const std::string& name)
{
  return is_one_of(name, {"content", "number", "type", "block size", "dimension", "space", "space dimension",
                          "sizes", "spacings", "thicknesses", "axis mins", "axis maxs", "space directions",
                          "centers", "kinds", "labels", "units", "min", "max", "old min", "old max", "endian",
                          "encoding", "line skip", "byte skip", "sample units", "space units", "space origin",
                          "measurement frame", "data file"});
}

// The named spaces of "space:" (teem's airEnum nrrdSpace, either spelling).
inline bool is_nrrd_space(const std::string& value)
{
  return is_one_of(lower(value), {"right-anterior-superior", "ras", "left-anterior-superior", "las",
                                  "left-posterior-superior", "lps", "right-anterior-superior-time", "rast",
                                  "left-anterior-superior-time", "last", "left-posterior-superior-time", "lpst",
                                  "scanner-xyz", "scanner-xyz-time", "3d-right-handed", "3d-left-handed",
                                  "3d-right-handed-time", "3d-left-handed-time"});
}

// The fields that take one value per axis: the format wants them after "dimension:".
inline bool is_nrrd_per_axis_field(const std::string& name)
{
  static const char* const names[] = {"sizes", "spacings", "thicknesses", "axis mins", "axis maxs", "centers",
                                      "centerings", "labels", "units", "kinds", "space directions"};
  for(const char* n : names)
    if(name == n) return true;
  return false;
}

// `"a" "b \" c"`: double-quoted strings (backslash escapes a quote) separated by blanks.
inline bool is_nrrd_quoted_list(const std::string& text)
{
  std::size_t i = 0;
  const std::size_t n = text.size();
  while(true) {
    while(i < n && (text[i] == ' ' || text[i] == '\t')) ++i;
    if(i == n) return true;
    if(text[i] != '"') return false;
    for(++i; i < n && text[i] != '"'; ++i)
      if(text[i] == '\\' && i + 1 < n) ++i;
    if(i == n) return false;  // unterminated
    ++i;
  }
}

struct Nrrd_header
{
  Voxel_type type;
  std::string type_text;
  std::array<std::int64_t, 3> dims{1, 1, 1};
  Image_geometry geometry;
  std::string encoding;
  int big_endian = -1;
  std::string data_path;      // where the data is (the file itself if attached)
  std::uint64_t data_offset = 0;  // after the header and the line skips
  std::int64_t byte_skip = 0;
};

inline Nrrd_header parse_nrrd_header(const std::string& path, const Read_options& options)
{
  Nrrd_header h;
  // The header, up to its blank line (attached data) or the end of the file (.nhdr).
  std::string text;
  bool attached = false;
  std::size_t header_end = 0;
  {
    Byte_source src(path, 0, Byte_source::PLAIN);
    char buf[4096];
    while(true) {
      const std::size_t got = src.read(buf, sizeof(buf));
      const std::size_t before = text.size();
      text.append(buf, got);
      if(before == 0 && (text.size() < 8 || text.compare(0, 7, "NRRD000") != 0))
        fail(path, "not a NRRD file (missing 'NRRD000X' magic)");
      const std::size_t search_from = before >= 3 ? before - 3 : 0;
      std::size_t e = text.find("\n\n", search_from);
      const std::size_t e2 = text.find("\n\r\n", search_from);
      if(e2 != std::string::npos && (e == std::string::npos || e2 < e)) {
        header_end = e2 + 3;
        attached = true;
        break;
      }
      if(e != std::string::npos) {
        header_end = e + 2;
        attached = true;
        break;
      }
      if(got < sizeof(buf)) {
        header_end = text.size();
        break;
      }
      if(text.size() > (std::size_t(1) << 20)) fail(path, "NRRD header longer than 1 MB");
    }
  }
  text.resize(header_end);
  // teem reads header lines as C strings: with a NUL in them it would see other fields than we check.
  if(text.find('\0') != std::string::npos) fail(path, "NUL byte in the NRRD header");
  for(char ch : text)
    if((unsigned char)ch < 0x20 && ch != '\t' && ch != '\r' && ch != '\n')
      fail(path, "control character " + std::to_string(int(ch)) + " in the NRRD header");

  std::map<std::string, std::string> fields;
  {
    std::istringstream lines(text);
    std::string line;
    std::getline(lines, line);  // magic
    if(!line.empty() && line.back() == '\r') line.pop_back();
    const char version = line.size() == 8 ? line[7] : '0';  // anything after "NRRD000X" makes teem leak
    if(version < '1' || version > '5') fail(path, "unsupported NRRD version '" + trim(line) + "'");
    while(std::getline(lines, line)) {
      if(!line.empty() && line.back() == '\r') line.pop_back();
      if(line.empty()) break;
      if(line[0] == '#') continue;
      if(line.find(":=") != std::string::npos) continue;  // key/value pair
      const std::size_t colon = line.find(": ");
      if(colon == std::string::npos) fail(path, "bad NRRD header line '" + line + "'");
      std::string name = lower(trim(line.substr(0, colon)));
      // Older spellings.
      if(name == "datafile") name = "data file";
      if(name == "lineskip") name = "line skip";
      if(name == "byteskip") name = "byte skip";
      if(name == "axismins") name = "axis mins";
      if(name == "axismaxs") name = "axis maxs";
      if(name == "centerings") name = "centers";
      if(name == "blocksize") name = "block size";
      if(name == "oldmin") name = "old min";
      if(name == "oldmax") name = "old max";
      if(name == "sampleunits") name = "sample units";
      if(name == "spaceunits") name = "space units";
      // teem copies field names and the words of "centers:" and "space:" into fixed-size stack
      // buffers (a long one smashes its stack; found by fuzzing): only known ones reach it.
      if(!is_nrrd_field(name)) fail(path, "unknown NRRD field '" + name.substr(0, 64) + "'");
      const std::string value = trim(line.substr(colon + 2));
      // teem 1.12 leaks on these refusals (found by fuzzing): refuse them before it sees them.
      if(is_nrrd_per_axis_field(name) && !fields.count("dimension"))
        fail(path, "NRRD field '" + name + ":' comes before 'dimension:'");
      if((name == "labels" || name == "units" || name == "space units") && !is_nrrd_quoted_list(value))
        fail(path, "bad NRRD " + name + " '" + value.substr(0, 64) + "' (expected \"quoted\" strings)");
      if(name == "centers")
        for(const std::string& w : split_words(value))
          if(!is_one_of(lower(w), {"cell", "node", "none", "???"})) fail(path, "bad NRRD center '" + w.substr(0, 64) + "'");
      if(name == "space" && !is_nrrd_space(value)) fail(path, "unknown NRRD space '" + value.substr(0, 64) + "'");
      std::int64_t block_size;
      if(name == "block size" && !(parse_int64(value, block_size) && block_size > 0))  // teem leaks on a bad one
        fail(path, "bad NRRD block size '" + value.substr(0, 64) + "'");
      if(fields.count(name)) fail(path, "NRRD field '" + name + ":' appears twice");
      fields[name] = value;
    }
  }
  auto has = [&](const char* f) { return fields.count(f) != 0; };
  auto get = [&](const char* f) -> const std::string& {
    const auto it = fields.find(f);
    if(it == fields.end()) fail(path, std::string("NRRD header has no '") + f + ":' field");
    return it->second;
  };

  std::int64_t dimension = 0;
  if(!parse_int64(get("dimension"), dimension)) fail(path, "bad NRRD dimension '" + get("dimension") + "'");
  if(dimension != 2 && dimension != 3)
    fail(path, "NRRD dimension " + std::to_string(dimension) + " is not 2 or 3 (a label image is 2D or 3D)");
  const std::vector<std::string> sizes = split_words(get("sizes"));
  if(std::int64_t(sizes.size()) != dimension)
    fail(path, "NRRD 'sizes:' has " + std::to_string(sizes.size()) + " values for dimension " + std::to_string(dimension));
  for(std::size_t d = 0; d < sizes.size(); ++d)
    if(!parse_int64(sizes[d], h.dims[d])) fail(path, "bad NRRD size '" + sizes[d] + "'");

  h.type_text = get("type");
  h.type = nrrd_voxel_type(h.type_text);
  if(!h.type.known()) fail(path, "unknown voxel type '" + h.type_text + "'");

  h.encoding = lower(get("encoding"));
  if(h.encoding == "gz") h.encoding = "gzip";
  if(h.encoding == "text" || h.encoding == "txt") h.encoding = "ascii";
  if(h.encoding == "bzip2" || h.encoding == "bz2" || h.encoding == "zrl")
    fail(path, "unsupported NRRD encoding '" + h.encoding + "' (raw, gzip, ascii or hex)");
  if(h.encoding != "raw" && h.encoding != "gzip" && h.encoding != "ascii" && h.encoding != "hex")
    fail(path, "unknown NRRD encoding '" + h.encoding + "'");

  if(has("endian")) {
    const std::string e = lower(get("endian"));
    if(e == "little") h.big_endian = 0;
    else if(e == "big") h.big_endian = 1;
    else fail(path, "unknown NRRD endian '" + e + "'");
  } else if(h.type.bytes > 1 && h.encoding != "ascii") {
    fail(path, "NRRD header has no 'endian:' field, needed for " + h.type_text + " data");
  }

  if(has("kinds")) {
    const std::vector<std::string> kinds = split_words(get("kinds"));
    if(std::int64_t(kinds.size()) != dimension) fail(path, "NRRD 'kinds:' does not have one kind per axis");
    for(std::size_t d = 0; d < kinds.size(); ++d) {
      const std::string k = lower(kinds[d]);
      if(k != "domain" && k != "space" && k != "time" && k != "???" && k != "none" && k != "list"
         && !((k == "stub" || k == "scalar") && h.dims[d] == 1))
        fail(path, "NRRD axis " + std::to_string(d) + " is of kind '" + kinds[d]
                     + "': a vector or colour image is not a label image");
    }
  }

  // Geometry: "spacings:" or the lengths of "space directions:", and "space origin:".
  Image_geometry& g = h.geometry;
  if(has("spacings")) {
    const std::vector<std::string> sp = split_words(get("spacings"));
    if(std::int64_t(sp.size()) != dimension) fail(path, "NRRD 'spacings:' does not have one value per axis");
    for(std::size_t d = 0; d < sp.size(); ++d) {
      double s;
      if(!parse_double(sp[d], s)) fail(path, "bad NRRD spacing '" + sp[d] + "'");
      g.spacing[d] = std::isnan(s) ? 1.0 : std::fabs(s);
    }
  }
  if(has("space directions")) {
    const std::vector<std::string> dirs = split_nrrd_vectors(get("space directions"));
    if(std::int64_t(dirs.size()) != dimension)
      fail(path, "NRRD 'space directions:' does not have one vector per axis");
    for(std::size_t d = 0; d < dirs.size(); ++d) {
      std::vector<double> v;
      bool none;
      if(!parse_nrrd_vector(dirs[d], v, none)) fail(path, "bad NRRD space direction '" + dirs[d] + "'");
      if(none) continue;
      double len2 = 0;
      for(double x : v) len2 += x * x;
      g.spacing[d] = std::sqrt(len2);
    }
  }
  if(has("space origin")) {
    std::vector<double> v;
    bool none;
    if(!parse_nrrd_vector(get("space origin"), v, none) || v.size() > 3)
      fail(path, "bad NRRD space origin '" + get("space origin") + "'");
    for(std::size_t d = 0; d < v.size(); ++d) g.origin[d] = v[d];
  }
  check_geometry(path, g);

  // Where the data is.
  std::int64_t line_skip = 0;
  if(has("line skip") && (!parse_int64(get("line skip"), line_skip) || line_skip < 0))
    fail(path, "bad NRRD line skip '" + get("line skip") + "'");
  if(has("byte skip") && (!parse_int64(get("byte skip"), h.byte_skip) || h.byte_skip < -1))
    fail(path, "bad NRRD byte skip '" + get("byte skip") + "'");
  if(h.byte_skip == -1 && h.encoding != "raw") fail(path, "NRRD byte skip -1 needs raw encoding");
  if(has("data file")) {
    const std::string df = get("data file");
    if(df.compare(0, 4, "LIST") == 0 || split_words(df).size() != 1)
      fail(path, "NRRD data split over several files ('data file: " + df + "') is not supported");
    h.data_path = sibling_path(path, df);
    h.data_offset = 0;
  } else {
    if(!attached) fail(path, "NRRD header has no blank line before the data and no 'data file:' field");
    h.data_path = path;
    h.data_offset = header_end;
  }
  if(line_skip > 0) {
    Byte_source src(h.data_path, h.data_offset, Byte_source::PLAIN, path);
    std::int64_t skipped = 0;
    char ch;
    while(skipped < line_skip) {
      if(src.read(&ch, 1) != 1) fail(path, "NRRD line skip goes past the end of the data file");
      ++h.data_offset;
      if(ch == '\n') ++skipped;
    }
  }

  const std::uint64_t n = checked_voxel_count(path, h.dims, options);
  refuse_float_unless_allowed(path, h.type, options);
  const std::uint64_t bytes = n * h.type.bytes;
  std::uint64_t data_size;
  if(!file_size(h.data_path, data_size)) fail(path, "NRRD data file '" + h.data_path + "' not found");
  if(h.encoding == "raw") {
    const std::uint64_t skip = h.byte_skip > 0 ? std::uint64_t(h.byte_skip) : 0;
    const std::uint64_t have = data_size >= h.data_offset + skip ? data_size - h.data_offset - skip : 0;
    if(have < bytes)
      fail(path, "truncated data: " + std::to_string(have) + " of " + std::to_string(bytes) + " bytes present");
  } else if(h.encoding == "gzip") {
    if(!has_gzip_magic(h.data_path, h.data_offset))
      fail(path, "NRRD gzip data does not start with the gzip magic bytes (corrupt gzip data)");
    require_data_bytes(h.data_path, h.data_offset, Byte_source::DEFLATE, bytes + std::uint64_t(h.byte_skip), path);
  } else {
    // Text encodings: at least one character per voxel (ascii) or two per byte (hex).
    const std::uint64_t need = h.encoding == "hex" ? 2 * bytes : n;
    const std::uint64_t have = data_size - std::min(data_size, h.data_offset);
    if(have < need)
      fail(path, "truncated data: " + std::to_string(have) + " bytes of " + h.encoding + " text for "
                   + std::to_string(n) + " voxels");
  }
  g.dims = {std::size_t(h.dims[0]), std::size_t(h.dims[1]), std::size_t(h.dims[2])};
  return h;
}

// Raw and gzip data are decoded here, not by teem: teem reads them into a buffer of its own (twice
// the image's memory with the copy into the image) in one read call, which leaves no fraction to
// report. teem still judges the header.
inline Any_label_image_3 decode_nrrd_data(const std::string& path, const Nrrd_header& h, const Read_options& options)
{
  const std::uint64_t bytes = std::uint64_t(h.dims[0] * h.dims[1] * h.dims[2]) * h.type.bytes;
  if(h.encoding == "raw") expect_bytes(bytes);  // gzip: declared by require_data_bytes (two passes)
  std::uint64_t offset = h.data_offset;
  if(h.encoding == "raw")
    offset += h.byte_skip == -1 ? require_file_size(h.data_path) - offset - bytes : std::uint64_t(h.byte_skip);
  Byte_source src(h.data_path, offset, h.encoding == "raw" ? Byte_source::PLAIN : Byte_source::DEFLATE, path);
  if(h.encoding == "gzip" && h.byte_skip > 0) {
    // The skip of a compressed encoding counts decompressed bytes.
    std::vector<unsigned char> sink(1 << 16);
    for(std::uint64_t left = std::uint64_t(h.byte_skip); left > 0;) {
      const std::size_t r = src.read(sink.data(), std::size_t(std::min<std::uint64_t>(left, sink.size())));
      if(r == 0) src.fail_here("truncated data: the byte skip goes past the end of the data");
      left -= r;
    }
  }
  return read_voxels(path, src, h.type, h.big_endian == 1, h.geometry, options);
}

inline Any_label_image_3 read_nrrd(const std::string& path, const Read_options& options, Image_file_info& info)
{
  info.format = "NRRD";
  const Nrrd_header h = parse_nrrd_header(path, options);
  info.format = "NRRD (" + h.encoding + (h.data_path != path ? ", detached data" : "") + ")";
  info.file_voxel_type = type_name(h.type);
  const bool decode_here = h.encoding == "raw" || h.encoding == "gzip";
#ifdef LDC_HAS_TEEM
  if(h.encoding == "gzip" && !nrrdEncodingGzip->available()) fail(path, "teem was built without gzip support");
  struct Nrrd_deleter
  {
    void operator()(Nrrd* n) const { if(n) nrrdNuke(n); }
  };
  struct Io_deleter
  {
    void operator()(NrrdIoState* n) const { if(n) nrrdIoStateNix(n); }
  };
  std::unique_ptr<Nrrd, Nrrd_deleter> nrrd(nrrdNew());
  std::unique_ptr<NrrdIoState, Io_deleter> io(nrrdIoStateNew());
  io->skipData = decode_here ? 1 : 0;
  if(!decode_here) expect_file_bytes(h.data_path, h.data_offset);  // teem reads the text once
  if(nrrdLoad(nrrd.get(), path.c_str(), io.get()) != 0) {
    char* err = biffGetDone(NRRD);
    std::string msg = err ? err : "unknown error";
    std::free(err);
    for(char& ch : msg)
      if(ch == '\n') ch = ' ';
    fail(path, "teem could not read the file: " + trim(msg));
  }
  std::array<std::size_t, 3> dims{1, 1, 1};
  for(unsigned d = 0; d < nrrd->dim && d < 3; ++d) dims[d] = nrrd->axis[d].size;
  if(nrrd->dim < 2 || nrrd->dim > 3 || dims != h.geometry.dims || (nrrd->data == nullptr) != decode_here)
    fail(path, "teem read dimensions different from the checked header");
  Voxel_type t;
  switch(nrrd->type) {
  case nrrdTypeChar: t = {'i', 1}; break;
  case nrrdTypeUChar: t = {'u', 1}; break;
  case nrrdTypeShort: t = {'i', 2}; break;
  case nrrdTypeUShort: t = {'u', 2}; break;
  case nrrdTypeInt: t = {'i', 4}; break;
  case nrrdTypeUInt: t = {'u', 4}; break;
  case nrrdTypeLLong: t = {'i', 8}; break;
  case nrrdTypeULLong: t = {'u', 8}; break;
  case nrrdTypeFloat: t = {'f', 4}; break;
  case nrrdTypeDouble: t = {'f', 8}; break;
  default: fail(path, "unknown voxel type");
  }
  if(t.kind != h.type.kind || t.bytes != h.type.bytes)
    fail(path, "teem read a voxel type different from the checked header");
  if(decode_here) return decode_nrrd_data(path, h, options);
  return to_label_image(path, nrrd->data, t, h.geometry, options);
#else
  if(decode_here) return decode_nrrd_data(path, h, options);
  fail(path, "NRRD " + h.encoding + " encoding needs teem, which was not found at build time");
#endif
}

} // namespace internal
} // namespace IO
} // namespace Labeled_dual_contouring
} // namespace CGAL

#endif
