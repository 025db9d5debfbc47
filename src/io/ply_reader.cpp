// PLY body reader: ASCII and binary in both byte orders, any vertex properties, any face list
// types. Counts are checked against the bytes that follow the header before anything is
// allocated, and every read is bounds-checked, so a hostile file fails with a Status.
#include <bit>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <type_traits>

#include "io/ply_header.h"
#include "io/text_util.h"
#include "salient/io.h"

namespace salient {
namespace {

using io_detail::PlyElement;
using io_detail::PlyFormat;
using io_detail::PlyHeader;
using io_detail::PlyProperty;

enum class Got : uint8_t { kOk, kEnd, kBad };

// Range of each integer type, used to reject ASCII values that the declared type cannot hold.
bool fits(ScalarType t, double v) {
  switch (t) {
    case ScalarType::kInt8: return v >= -128 && v <= 127;
    case ScalarType::kUInt8: return v >= 0 && v <= 255;
    case ScalarType::kInt16: return v >= -32768 && v <= 32767;
    case ScalarType::kUInt16: return v >= 0 && v <= 65535;
    case ScalarType::kInt32: return v >= -2147483648.0 && v <= 2147483647.0;
    case ScalarType::kUInt32: return v >= 0 && v <= 4294967295.0;
    default: return true;
  }
}

class BinarySource {
 public:
  BinarySource(const uint8_t* begin, const uint8_t* end, bool big_endian)
      : begin_(begin), p_(begin), end_(end), swap_(big_endian != (std::endian::native == std::endian::big)) {}

  Got read(ScalarType t, double* v) {
    const size_t n = io_detail::scalar_size(t);
    if (static_cast<size_t>(end_ - p_) < n) return Got::kEnd;
    uint8_t b[8];
    std::memcpy(b, p_, n);
    p_ += n;
    if (swap_)
      for (size_t i = 0; i < n / 2; ++i) std::swap(b[i], b[n - 1 - i]);
    switch (t) {
      case ScalarType::kInt8: *v = static_cast<int8_t>(b[0]); break;
      case ScalarType::kUInt8: *v = b[0]; break;
      case ScalarType::kInt16: *v = load<int16_t>(b); break;
      case ScalarType::kUInt16: *v = load<uint16_t>(b); break;
      case ScalarType::kInt32: *v = load<int32_t>(b); break;
      case ScalarType::kUInt32: *v = load<uint32_t>(b); break;
      case ScalarType::kFloat32: *v = load<float>(b); break;
      case ScalarType::kFloat64: *v = load<double>(b); break;
    }
    return Got::kOk;
  }
  // Skips `count` values of type t in one checked jump (nothing consumed when too short).
  Got skip(ScalarType t, uint64_t count) {
    const uint64_t n = io_detail::mul_sat(count, io_detail::scalar_size(t));
    if (n > static_cast<uint64_t>(end_ - p_)) return Got::kEnd;
    p_ += n;
    return Got::kOk;
  }
  size_t offset() const { return static_cast<size_t>(p_ - begin_); }
  size_t remaining() const { return static_cast<size_t>(end_ - p_); }
  size_t size() const { return static_cast<size_t>(end_ - begin_); }

 private:
  template <typename T>
  static T load(const uint8_t* b) {
    T x;
    std::memcpy(&x, b, sizeof x);
    return x;
  }
  const uint8_t* begin_;
  const uint8_t* p_;
  const uint8_t* end_;
  bool swap_;
};

class AsciiSource {
 public:
  AsciiSource(const uint8_t* begin, const uint8_t* end)
      : begin_(reinterpret_cast<const char*>(begin)), p_(begin_), end_(reinterpret_cast<const char*>(end)) {}

  Got read(ScalarType t, double* v) {
    while (p_ < end_ && io_detail::is_space(*p_)) ++p_;
    if (p_ == end_) return Got::kEnd;
    const char* s = p_;
    while (p_ < end_ && !io_detail::is_space(*p_)) ++p_;
    if (!io_detail::parse_double(std::string_view(s, static_cast<size_t>(p_ - s)), v)) return Got::kBad;
    // Integer properties must hold integers of their range (some writers print "255.0": fine).
    if (io_detail::is_integer_type(t) && (std::floor(*v) != *v || !fits(t, *v))) return Got::kBad;
    // A float property holds a float, as it would in a binary file: "0.1" becomes 0.1f, so ASCII
    // and binary readings of one mesh agree and attribute values always fit their type.
    if (t == ScalarType::kFloat32) {
      if (std::isfinite(*v) && std::fabs(*v) > std::numeric_limits<float>::max()) return Got::kBad;
      *v = static_cast<double>(static_cast<float>(*v));
    }
    return Got::kOk;
  }
  // Skipped values are still checked against their type: a bad token is bad wherever it is.
  Got skip(ScalarType t, uint64_t count) {
    double v = 0;
    for (uint64_t i = 0; i < count; ++i)
      if (const Got g = read(t, &v); g != Got::kOk) return g;
    return Got::kOk;
  }
  size_t offset() const { return static_cast<size_t>(p_ - begin_); }
  size_t size() const { return static_cast<size_t>(end_ - begin_); }
  bool only_blanks_left() const {
    for (const char* q = p_; q < end_; ++q)
      if (!io_detail::is_space(*q)) return false;
    return true;
  }

 private:
  const char* begin_;
  const char* p_;
  const char* end_;
};

// Smallest body size the header's counts imply: binary, the fixed bytes of each item with empty
// lists; ASCII, one character plus one separator per value. Refusing early means a 100-byte file
// claiming a billion vertices fails before a billion-entry allocation.
uint64_t min_body_bytes(const PlyHeader& h) {
  uint64_t total = 0;
  for (const PlyElement& e : h.elements) {
    uint64_t per_item = 0;
    for (const PlyProperty& p : e.properties) {
      if (h.format == PlyFormat::kAscii)
        per_item += 2;
      else
        per_item += io_detail::scalar_size(p.is_list ? p.count_type : p.type);
    }
    total = io_detail::add_sat(total, io_detail::mul_sat(e.count, per_item));
  }
  return (h.format == PlyFormat::kAscii && total > 0) ? total - 1 : total;
}

// The reading proper, one instance per call; Source is BinarySource or AsciiSource.
template <typename Source>
class BodyReader {
 public:
  BodyReader(const PlyHeader& h, Source src, ReadReport* report) : h_(h), src_(src), report_(report) {}

  Expected<Mesh> run() {
    const PlyElement* vertex = nullptr;
    for (const PlyElement& e : h_.elements)
      if (e.name == "vertex") vertex = &e;
    if (!vertex) return Status(StatusCode::kCorruptData, "PLY has no vertex element");
    SALIENT_RETURN_IF_ERROR(io_detail::check_claimed_vertices(vertex->count, "PLY"));
    SALIENT_RETURN_IF_ERROR(plan_vertex(*vertex));
    for (const PlyElement& e : h_.elements)
      if (e.name == "face") SALIENT_RETURN_IF_ERROR(plan_faces(e));
    // Only now, with the header known to make sense, are its counts weighed against the body,
    // and only after that is anything allocated for them.
    const uint64_t need = min_body_bytes(h_);
    if (need > src_.size())
      return Status(StatusCode::kTruncated,
                    "PLY header's element counts need at least " + std::to_string(need) + " bytes but only " +
                        std::to_string(src_.size()) + " follow the header",
                    static_cast<int64_t>(h_.body_offset));
    mesh_.positions.assign(vertex->count, Position{0, 0, 0});
    for (auto& a : mesh_.attributes) a.values.assign(vertex->count, 0.0);
    FaceBuilder faces{&mesh_.triangles};
    for (const PlyElement& e : h_.elements) {
      if (&e == vertex) {
        SALIENT_RETURN_IF_ERROR(read_vertices(e));
      } else if (e.name == "face") {
        SALIENT_RETURN_IF_ERROR(read_faces(e, vertex->count, &faces));
      } else {
        SALIENT_RETURN_IF_ERROR(skip_element(e));
        if (e.count > 0) note("skipped PLY element '" + e.name + "' (" + std::to_string(e.count) + " items)");
      }
    }
    faces.add_notes(report_);
    if constexpr (std::is_same_v<Source, AsciiSource>) {
      if (!src_.only_blanks_left()) note("ignored data after the last PLY element");
    } else {
      if (src_.remaining() > 0) note("ignored " + std::to_string(src_.remaining()) + " bytes after the PLY body");
    }
    SALIENT_RETURN_IF_ERROR(io_detail::check_read_mesh(mesh_, "PLY"));
    return std::move(mesh_);
  }

 private:
  using FaceBuilder = io_detail::FaceBuilder;

  uint64_t body_bytes() const { return src_.size(); }
  void note(std::string s) {
    if (report_) report_->notes.push_back(std::move(s));
  }
  Status truncated(const PlyElement& e, uint64_t item) const {
    return {StatusCode::kTruncated,
            "PLY body ends inside element '" + e.name + "' item " + std::to_string(item) + " of " +
                std::to_string(e.count),
            static_cast<int64_t>(h_.body_offset + src_.offset())};
  }
  Status bad_value(const PlyElement& e, uint64_t item, const PlyProperty& p) const {
    return {StatusCode::kCorruptData,
            "PLY " + e.name + " " + std::to_string(item) + ": bad value for property '" + p.name + "' (" +
                ply_type_name(p.type) + ")",
            static_cast<int64_t>(h_.body_offset + src_.offset())};
  }
  Status fail(Got g, const PlyElement& e, uint64_t item, const PlyProperty& p) const {
    return g == Got::kEnd ? truncated(e, item) : bad_value(e, item, p);
  }

  // Decides where each vertex property goes: slot 0..2 for x, y, z, else an attribute index + 3.
  Status plan_vertex(const PlyElement& v) {
    int xyz[3] = {-1, -1, -1};
    for (const PlyProperty& p : v.properties) {
      if (p.is_list)
        return {StatusCode::kCorruptData,
                "PLY vertex property '" + p.name + "' is a list; list properties on vertices are not supported"};
      const int axis = p.name == "x" ? 0 : p.name == "y" ? 1 : p.name == "z" ? 2 : -1;
      if (axis >= 0) {
        xyz[axis] = 1;
        slots_.push_back(static_cast<size_t>(axis));
      } else {
        slots_.push_back(3 + mesh_.attributes.size());
        mesh_.attributes.push_back({p.name, p.type, {}});
      }
    }
    for (int a = 0; a < 3; ++a)
      if (xyz[a] < 0)
        return {StatusCode::kCorruptData, std::string("PLY vertex element has no '") + "xyz"[a] + "' property"};
    return Status::ok();
  }

  // Finds the index list among the face properties; the others are skipped while reading.
  Status plan_faces(const PlyElement& e) {
    std::string skipped;
    for (size_t k = 0; k < e.properties.size(); ++k) {
      const PlyProperty& p = e.properties[k];
      if (face_list_ < 0 && p.is_list && (p.name == "vertex_indices" || p.name == "vertex_index")) {
        if (!io_detail::is_integer_type(p.type))
          return {StatusCode::kCorruptData, "PLY face list '" + p.name + "' has a non-integer item type"};
        face_list_ = static_cast<int>(k);
      } else {
        skipped += (skipped.empty() ? "" : ", ") + p.name;
      }
    }
    if (face_list_ < 0 && e.count > 0)
      return {StatusCode::kCorruptData, "PLY face element has no 'vertex_indices' list property"};
    if (!skipped.empty() && e.count > 0) note("skipped PLY face properties: " + skipped);
    return Status::ok();
  }

  Status read_vertices(const PlyElement& e) {
    for (uint64_t i = 0; i < e.count; ++i)
      for (size_t k = 0; k < e.properties.size(); ++k) {
        double v = 0;
        const Got g = src_.read(e.properties[k].type, &v);
        if (g != Got::kOk) return fail(g, e, i, e.properties[k]);
        const size_t s = slots_[k];
        if (s < 3)
          mesh_.positions[i][s] = v;
        else
          mesh_.attributes[s - 3].values[i] = v;
      }
    return Status::ok();
  }

  Status read_faces(const PlyElement& e, uint64_t vertex_count, FaceBuilder* faces) {
    const int list = face_list_;
    if (list < 0) return Status::ok();  // plan_faces() allowed this only for an empty element
    // Reserve for the faces the body can really hold as triangles, not the header's claim: empty
    // lists cost one byte each, and reserving 12 bytes per such byte would amplify a hostile file.
    const PlyProperty& lp = e.properties[static_cast<size_t>(list)];
    const uint64_t per_triangle = std::is_same_v<Source, AsciiSource>
                                      ? 8  // "3 0 1 2\n"
                                      : io_detail::scalar_size(lp.count_type) + 3 * io_detail::scalar_size(lp.type);
    mesh_.triangles.reserve(std::min<uint64_t>(e.count, body_bytes() / per_triangle));
    for (uint64_t i = 0; i < e.count; ++i)
      for (size_t k = 0; k < e.properties.size(); ++k) {
        const PlyProperty& p = e.properties[k];
        if (static_cast<int>(k) != list) {
          SALIENT_RETURN_IF_ERROR(skip_property(e, i, p));
          continue;
        }
        double n = 0;
        const Got g = src_.read(p.count_type, &n);
        if (g != Got::kOk) return fail(g, e, i, p);
        if (n < 0) return {StatusCode::kCorruptData, "PLY face " + std::to_string(i) + " has a negative vertex count"};
        faces->begin(static_cast<uint64_t>(n));
        for (uint64_t c = 0; c < static_cast<uint64_t>(n); ++c) {
          double v = 0;
          const Got gv = src_.read(p.type, &v);
          if (gv != Got::kOk) return fail(gv, e, i, p);
          // Negated, so that a NaN from a float-typed list is refused too; printed as a double,
          // since a float-typed index may be beyond any integer type.
          if (!(v >= 0 && v < static_cast<double>(vertex_count))) {
            char text[32];
            std::snprintf(text, sizeof text, "%.17g", v);
            return {StatusCode::kCorruptData,
                    "PLY face " + std::to_string(i) + " references vertex " + text + " but there are " +
                        std::to_string(vertex_count) + " vertices",
                    static_cast<int64_t>(h_.body_offset + src_.offset())};
          }
          faces->corner(static_cast<uint32_t>(v));
        }
      }
    return Status::ok();
  }

  Status skip_property(const PlyElement& e, uint64_t item, const PlyProperty& p) {
    uint64_t count = 1;
    if (p.is_list) {
      double n = 0;
      const Got g = src_.read(p.count_type, &n);
      if (g != Got::kOk) return fail(g, e, item, p);
      if (n < 0)
        return {StatusCode::kCorruptData, "PLY " + e.name + " " + std::to_string(item) + ": negative count in list '" +
                                              p.name + "'"};
      count = static_cast<uint64_t>(n);
    }
    if (const Got g = src_.skip(p.type, count); g != Got::kOk) return fail(g, e, item, p);
    return Status::ok();
  }

  Status skip_element(const PlyElement& e) {
    bool fixed = true;
    for (const PlyProperty& p : e.properties) fixed = fixed && !p.is_list;
    if (e.properties.empty()) return Status::ok();  // no bytes at all; nothing to loop over
    if constexpr (std::is_same_v<Source, BinarySource>) {
      if (fixed) {  // one bounds-checked jump instead of a loop over items
        uint64_t item_size = 0;
        for (const PlyProperty& p : e.properties) item_size += io_detail::scalar_size(p.type);
        if (src_.skip(ScalarType::kUInt8, io_detail::mul_sat(e.count, item_size)) != Got::kOk)
          return truncated(e, src_.remaining() / item_size);
        return Status::ok();
      }
    }
    for (uint64_t i = 0; i < e.count; ++i)
      for (const PlyProperty& p : e.properties) SALIENT_RETURN_IF_ERROR(skip_property(e, i, p));
    return Status::ok();
  }

  const PlyHeader& h_;
  Source src_;
  ReadReport* report_;
  Mesh mesh_;
  std::vector<size_t> slots_;
  int face_list_ = -1;
};

}  // namespace

Expected<Mesh> read_ply(const std::vector<uint8_t>& bytes, ReadReport* report) {
  auto header = io_detail::parse_ply_header(bytes);
  if (!header) return header.status();
  const PlyHeader& h = *header;
  const uint8_t* b = bytes.data() + h.body_offset;
  const uint8_t* e = bytes.data() + bytes.size();
  if (h.format == PlyFormat::kAscii) return BodyReader<AsciiSource>(h, AsciiSource(b, e), report).run();
  return BodyReader<BinarySource>(h, BinarySource(b, e, h.format == PlyFormat::kBinaryBigEndian), report).run();
}

}  // namespace salient
