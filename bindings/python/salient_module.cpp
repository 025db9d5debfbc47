// Python bindings (pybind11): encode and decode on numpy arrays, the progressive decoder as a
// class, and salient.Error for every Status, carrying its code (README, "Python").
//
// Arrays cross as copies: positions (N, 3) float64, faces (M, 3) uint32, properties a dict of
// (N,) arrays keyed by attribute name whose dtype is the attribute's type (uint8 red, float32
// quality, ...), as the PLY reader would give them.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cstdint>
#include <cstring>
#include <optional>
#include <string>
#include <vector>

#include "salient/decoder.h"
#include "salient/encoder.h"
#include "salient/mesh.h"
#include "salient/params.h"
#include "salient/status.h"

namespace py = pybind11;
using namespace salient;

namespace {

// The C++ side of salient.Error: the Status to report.
struct StatusError {
  Status status;
};

[[noreturn]] void raise(const Status& s) { throw StatusError{s}; }

// salient.Error.code: the StatusCode as a Python identifier.
const char* code_identifier(StatusCode code) {
  switch (code) {
    case StatusCode::kOk: return "ok";
    case StatusCode::kInvalidArgument: return "invalid_argument";
    case StatusCode::kCorruptData: return "corrupt_data";
    case StatusCode::kTruncated: return "truncated";
    case StatusCode::kUnsupportedVersion: return "unsupported_version";
    case StatusCode::kLimitExceeded: return "limit_exceeded";
    case StatusCode::kIo: return "io";
  }
  return "unknown";
}

template <typename T>
T value_or_raise(Expected<T>&& e) {
  if (!e) raise(e.status());
  return std::move(*e);
}

ScalarType scalar_type_of(const py::dtype& d, const std::string& name) {
  switch (d.kind()) {
    case 'u':
      if (d.itemsize() == 1) return ScalarType::kUInt8;
      if (d.itemsize() == 2) return ScalarType::kUInt16;
      if (d.itemsize() == 4) return ScalarType::kUInt32;
      break;
    case 'i':
      if (d.itemsize() == 1) return ScalarType::kInt8;
      if (d.itemsize() == 2) return ScalarType::kInt16;
      if (d.itemsize() == 4) return ScalarType::kInt32;
      break;
    case 'f':
      if (d.itemsize() == 4) return ScalarType::kFloat32;
      if (d.itemsize() == 8) return ScalarType::kFloat64;
      break;
    case 'b': return ScalarType::kUInt8;
    default: break;
  }
  raise({StatusCode::kInvalidArgument, "property '" + name + "': dtype " + d.attr("name").cast<std::string>() +
                                           " has no attribute type (8/16/32-bit integers, float32, float64)"});
}

template <typename T>
py::array_t<T> column(const std::vector<double>& values) {
  py::array_t<T> a(static_cast<py::ssize_t>(values.size()));
  T* out = a.mutable_data();
  for (size_t i = 0; i < values.size(); ++i) out[i] = static_cast<T>(values[i]);
  return a;
}

py::array attribute_array(const VertexAttribute& a) {
  switch (a.type) {
    case ScalarType::kInt8: return column<int8_t>(a.values);
    case ScalarType::kUInt8: return column<uint8_t>(a.values);
    case ScalarType::kInt16: return column<int16_t>(a.values);
    case ScalarType::kUInt16: return column<uint16_t>(a.values);
    case ScalarType::kInt32: return column<int32_t>(a.values);
    case ScalarType::kUInt32: return column<uint32_t>(a.values);
    case ScalarType::kFloat32: return column<float>(a.values);
    case ScalarType::kFloat64: return column<double>(a.values);
  }
  return column<double>(a.values);
}

py::tuple mesh_tuple(const Mesh& m) {
  py::array_t<double> positions({static_cast<py::ssize_t>(m.positions.size()), py::ssize_t{3}});
  if (!m.positions.empty()) std::memcpy(positions.mutable_data(), m.positions.data(), m.positions.size() * sizeof(Position));
  py::array_t<uint32_t> faces({static_cast<py::ssize_t>(m.triangles.size()), py::ssize_t{3}});
  if (!m.triangles.empty()) std::memcpy(faces.mutable_data(), m.triangles.data(), m.triangles.size() * sizeof(Triangle));
  py::dict properties;
  for (const VertexAttribute& a : m.attributes) properties[py::str(a.name)] = attribute_array(a);
  return py::make_tuple(positions, faces, properties);
}

Mesh mesh_of(const py::array_t<double, py::array::c_style | py::array::forcecast>& positions,
             const py::array_t<int64_t, py::array::c_style | py::array::forcecast>& faces, const py::dict& properties) {
  if (positions.ndim() != 2 || positions.shape(1) != 3)
    raise({StatusCode::kInvalidArgument, "positions must be an (N, 3) array"});
  if (faces.size() != 0 && (faces.ndim() != 2 || faces.shape(1) != 3))
    raise({StatusCode::kInvalidArgument, "faces must be an (M, 3) array of vertex indices"});
  Mesh m;
  const auto n = static_cast<size_t>(positions.shape(0));
  m.positions.resize(n);
  if (n) std::memcpy(m.positions.data(), positions.data(), n * sizeof(Position));
  const int64_t* f = faces.data();
  for (py::ssize_t i = 0; faces.size() != 0 && i < faces.shape(0); ++i) {
    Triangle t{};
    for (int k = 0; k < 3; ++k) {
      const int64_t v = f[3 * i + k];
      if (v < 0 || static_cast<uint64_t>(v) >= n)
        raise({StatusCode::kInvalidArgument, "face " + std::to_string(i) + " has vertex index " + std::to_string(v) +
                                                 " out of range"});
      t[static_cast<size_t>(k)] = static_cast<uint32_t>(v);
    }
    m.triangles.push_back(t);
  }
  for (const auto& [key, value] : properties) {
    const std::string name = py::str(key);
    const py::array raw = py::array::ensure(value);
    if (!raw) raise({StatusCode::kInvalidArgument, "property '" + name + "' is not an array"});
    VertexAttribute a;
    a.name = name;
    a.type = scalar_type_of(raw.dtype(), name);
    const auto values = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(raw);
    if (values.ndim() != 1 || static_cast<size_t>(values.shape(0)) != n)
      raise({StatusCode::kInvalidArgument, "property '" + name + "' must hold one value per vertex"});
    a.values.assign(values.data(), values.data() + n);
    m.attributes.push_back(std::move(a));
  }
  return m;
}

// encode(positions, faces, properties=None, **options): the options are those of `salient encode`.
py::bytes encode_py(const py::array_t<double, py::array::c_style | py::array::forcecast>& positions,
                    const py::array_t<int64_t, py::array::c_style | py::array::forcecast>& faces,
                    const std::optional<py::dict>& properties, int position_bits, const std::string& split,
                    const std::string& color, int normal_bits, int scalar_bits, int nmax,
                    std::optional<uint32_t> data_share) {
  const Mesh mesh = mesh_of(positions, faces, properties.value_or(py::dict()));
  StreamParams params;
  params.position_bits = position_bits;
  params.split = value_or_raise(parse_split_mode(split));
  params.properties.color = value_or_raise(parse_color_space(color));
  params.properties.normal_bits = normal_bits;
  params.properties.scalar_bits = scalar_bits;
  params.nmax = nmax;
  // As the CLI: without data_share the encoder chooses the cut policy (EncoderOptions).
  EncoderOptions options;
  options.choose_data_cuts = !data_share;
  if (data_share) params.data_share = *data_share;
  if (Status s = params.validate(); !s) raise(s);
  EncodeResult r;
  {
    py::gil_scoped_release unlocked;
    Expected<EncodeResult> e = encode(mesh, params, options);
    if (!e) {
      py::gil_scoped_acquire locked;
      raise(e.status());
    }
    r = std::move(*e);
  }
  return {reinterpret_cast<const char*>(r.bytes.data()), r.bytes.size()};
}

py::tuple decode_py(const py::bytes& data, std::optional<uint64_t> max_bytes) {
  const std::string_view bytes = data;
  DecodeOptions options;
  options.track_cost = false;
  if (max_bytes) options.max_bytes = *max_bytes;
  Expected<DecodeResult> r = decode({reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size()}, options);
  if (!r) raise(r.status());
  return mesh_tuple(r->mesh);
}

}  // namespace

PYBIND11_MODULE(salient, m) {
  m.doc() = "salient: progressive mesh compression (.spm streams) on numpy arrays";

  static py::exception<StatusError> error(m, "Error");
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const StatusError& e) {
      // salient.Error(message) with .code ("corrupt_data", ...), .exit_code (the CLI's) and
      // .offset (the byte of a decode error, else None).
      py::object instance = py::handle(error.ptr())(e.status.to_string());  // the type, called
      instance.attr("code") = code_identifier(e.status.code());
      instance.attr("exit_code") = exit_code_for(e.status.code());
      instance.attr("offset") = e.status.byte_offset() >= 0 ? py::object(py::int_(e.status.byte_offset())) : py::none();
      PyErr_SetObject(error.ptr(), instance.ptr());
    }
  });

  m.def("encode", &encode_py, py::arg("positions"), py::arg("faces"), py::arg("properties") = py::none(),
        py::kw_only(), py::arg("position_bits") = 14, py::arg("split") = "middle", py::arg("color") = "rgb8",
        py::arg("normal_bits") = 10, py::arg("scalar_bits") = 16, py::arg("nmax") = 8, py::arg("data_share") = py::none(),
        "Encodes a mesh into a .spm stream (bytes). positions (N, 3), faces (M, 3) vertex indices (empty for a "
        "point cloud), properties {name: (N,) array}; the options are those of `salient encode`.");
  m.def("decode", &decode_py, py::arg("data"), py::arg("max_bytes") = py::none(),
        "Decodes a .spm stream, or its first max_bytes bytes: (positions, faces, properties).");

  py::class_<ProgressiveDecoder>(m, "ProgressiveDecoder", "Decodes a stream as its bytes arrive (feed()).")
      .def(py::init<>())
      .def(
          "feed",
          [](ProgressiveDecoder& d, const py::bytes& data) {
            const std::string_view bytes = data;
            if (Status s = d.feed({reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size()}); !s) raise(s);
          },
          py::arg("data"), "Appends bytes and decodes every event they complete.")
      .def_property_readonly("has_header", &ProgressiveDecoder::has_header)
      .def_property_readonly("complete", &ProgressiveDecoder::complete)
      .def_property_readonly("events_decoded", &ProgressiveDecoder::events_decoded)
      .def_property_readonly("bytes_consumed", &ProgressiveDecoder::bytes_consumed)
      .def_property_readonly("vertex_count",
                             [](const ProgressiveDecoder& d) -> py::object {
                               if (!d.has_header()) return py::none();
                               return py::int_(d.header().vertex_count);
                             })
      .def(
          "mesh", [](const ProgressiveDecoder& d) { return mesh_tuple(d.current_mesh()); },
          "The current level of detail: (positions, faces, properties).");
}
