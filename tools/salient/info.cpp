// `salient info`: the header fields of a stream by their docs/FORMAT.md names, then where its
// bits went. Text and JSON print the same table of fields.
#include <cstdio>
#include <span>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "cli_util.h"
#include "commands.h"
#include "json_writer.h"
#include "output_format.h"
#include "salient/decoder.h"
#include "salient/io.h"
#include "salient/params.h"
#include "salient/stream_info.h"

namespace salient::cli {
namespace {

using Json = nlohmann::ordered_json;

/// One row of the table. JSON prints `value` under `name`; text prints `name` and the value's
/// own text (strings bare, numbers as fmt prints them, arrays space-separated), or, where the
/// text says more than the value, one line per entry of `lines` under `line_name`.
struct Field {
  std::string name;
  Json value;
  std::vector<std::string> lines = {};
  std::string line_name = {};
};

std::string text_of(const Json& v) {
  if (v.is_string()) return v.get<std::string>();
  if (v.is_number_float()) return fmt::format("{}", v.get<double>());
  if (v.is_array()) {
    std::vector<std::string> items;
    for (const Json& e : v) items.push_back(text_of(e));
    return join(items, " ");
  }
  return v.dump();
}

std::vector<Field> header_fields(const StreamHeader& h, size_t file_bytes) {
  std::vector<Field> f;
  f.push_back({"format_version", h.format_version});
  f.push_back({"position_bits", h.params.position_bits});
  f.push_back({"split", split_mode_name(h.params.split)});
  if (h.params.split == SplitMode::kData) {
    f.push_back({"nmax", h.params.nmax});
    f.push_back({"data_share", h.params.data_share});
  }
  f.push_back({"order", refinement_order_name(h.params.order)});
  if (h.params.order == RefinementOrder::kData) {
    f.push_back({"order_gain", h.params.order_gain});
    f.push_back({"order_step", h.params.order_step});
    f.push_back({"order_bend", h.params.order_bend});
    f.push_back({"order_reach", h.params.order_reach});
  }
  f.push_back({"centroid_threshold", h.params.centroid_threshold});
  if (h.params.centroid_threshold > 0) f.push_back({"centroid_bits", h.params.centroid_bits});
  f.push_back({"placement", placement_name(h.params.placement)});
  f.push_back({"outline", outline_name(h.params.outline)});
  if (h.params.outline != Outline::kKept) f.push_back({"outline_bits", h.params.outline_bits});
  f.push_back({"drawn_means", drawn_means_name(h.params.drawn_means)});
  f.push_back({"vertex_count", h.vertex_count});
  f.push_back({"triangle_count", h.triangle_count});
  f.push_back({"isolated_count", h.isolated_count});
  f.push_back({"origin", Json::array({h.origin[0], h.origin[1], h.origin[2]})});
  f.push_back({"cube_size", h.cube_size});
  f.push_back({"header_bytes", h.header_bytes});
  Field props{"properties", Json::array(), {}, "property"};
  for (const PropertyDescriptor& d : h.properties) {
    props.value.push_back(d.label());
    std::vector<std::string> bits;
    for (uint8_t b : d.bits) bits.push_back(std::to_string(b));
    props.lines.push_back(fmt::format("{} bits {}{}{}", d.label(), join(bits, ","),
                                      d.kind == PropertyKind::kColor ? std::string(" ") + color_space_name(d.color_space)
                                                                     : std::string(),
                                      h.params.order == RefinementOrder::kData
                                          ? fmt::format(" order_weight {}", d.order_weight)
                                          : std::string()) +
                          (d.mean_slack ? fmt::format(" mean_slack {}", d.mean_slack) : std::string()));
  }
  f.push_back(std::move(props));
  f.push_back({"payload_bytes", h.payload_bytes});
  f.push_back({"file_bytes", file_bytes});
  return f;
}

void print_text(const std::vector<Field>& fields) {
  for (const Field& f : fields) {
    if (f.line_name.empty()) {
      fmt::print("{:<15} {}\n", f.name, text_of(f.value));
    } else {
      for (const std::string& line : f.lines) fmt::print("{:<15} {}\n", f.line_name, line);
    }
  }
}

/// Where the bits went: per part of the stream and per property, in bits and bpv.
struct CostRow {
  std::string name;
  double bits;
};

std::vector<CostRow> cost_rows(const StreamHeader& h, const CostReport& cost, size_t file_bytes) {
  std::vector<CostRow> rows;
  for (size_t p = 0; p < static_cast<size_t>(CostPart::kCount); ++p)
    rows.push_back({cost_part_name(static_cast<CostPart>(p)), part_bits(cost, static_cast<CostPart>(p))});
  for (size_t p = 0; p < h.properties.size(); ++p) rows.push_back({h.properties[p].label(), cost.property_bits[p]});
  rows.push_back({"total", cost.total()});
  rows.push_back({"file", 8.0 * static_cast<double>(file_bytes)});
  return rows;
}

}  // namespace

Status run_info(const InfoArgs& args) {
  Expected<std::vector<uint8_t>> bytes = read_input_bytes(args.input);  // "-": standard input
  if (!bytes) return bytes.status();
  const std::span<const uint8_t> all(*bytes);
  Expected<StreamHeader> header = read_header(all);
  if (!header) return header.status();
  const StreamHeader& h = *header;
  const std::vector<Field> fields = header_fields(h, bytes->size());

  // Text output shows the header even when the payload turns out to be corrupt; JSON output is
  // all or nothing.
  if (!args.json) {
    print_text(fields);
    std::fflush(stdout);
  }

  Expected<DecodeResult> result = decode(all);
  if (!result) return result.status();
  const uint64_t v = h.vertex_count;
  const std::vector<CostRow> costs = cost_rows(h, result->cost, bytes->size());

  if (args.json) {
    JsonObject j;
    j.add("input", args.input);
    for (const Field& f : fields) j.add(f.name, f.value);
    j.add("events", result->events);
    j.add("complete", result->complete);
    for (const CostRow& c : costs) {
      // "file" is the file's size, not an information content: only its bpv.
      if (c.name != "file") j.add(c.name + "_bits", c.bits);
      j.add(c.name + "_bpv", bpv(c.bits, v));
    }
    fmt::print("{}", j.str());
    return Status::ok();
  }

  fmt::print("{:<15} {}{}\n", "events", result->events, result->complete ? " (complete)" : " (incomplete)");
  fmt::print("cost (information content of the decoded events, bpv over vertex_count):\n");
  for (const CostRow& c : costs) fmt::print("  {:<14}{:>14.1f} bits {:>9.3f} bpv\n", c.name, c.bits, bpv(c.bits, v));
  return Status::ok();
}

}  // namespace salient::cli
