#include "io/xdmf.hpp"

#include <cstdio>
#include <filesystem>
#include <system_error>

#include "scc/core/error.hpp"

namespace scc::io::xdmf {

namespace {

std::string escape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string number(double value) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.15g", value);
  return buf;
}

// One HDF DataItem: `dims` like "12 3", `type` like NumberType="Float" Precision="8".
std::string data_item(const std::string& indent, const std::string& dims, const std::string& type,
                      const std::string& h5_name, const std::string& dataset) {
  return indent + "<DataItem Dimensions=\"" + dims + "\" " + type + " Format=\"HDF\">" + escape(h5_name) + ":" +
         escape(dataset) + "</DataItem>\n";
}

std::string attribute(const std::string& name, const std::string& kind, const std::string& dims,
                      const std::string& type, const std::string& h5_name, const std::string& dataset) {
  return "        <Attribute Name=\"" + escape(name) + "\" AttributeType=\"" + kind + "\" Center=\"Node\">\n" +
         data_item("          ", dims, type, h5_name, dataset) + "        </Attribute>\n";
}

}  // namespace

std::string document(const std::string& h5_name, const std::string& run_name,
                     const std::vector<FrameRecord>& frames) {
  const std::string f64 = "NumberType=\"Float\" Precision=\"8\"";
  const std::string i8 = "NumberType=\"Char\" Precision=\"1\"";
  std::string xml =
      "<?xml version=\"1.0\" ?>\n"
      "<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n"
      "<Xdmf Version=\"3.0\" xmlns:xi=\"http://www.w3.org/2001/XInclude\">\n"
      "  <Domain>\n"
      "    <Grid Name=\"" +
      escape(run_name) + "\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (const FrameRecord& f : frames) {
    if (f.count == 0) continue;
    const std::string n = std::to_string(f.count);
    const std::string name = f.group.substr(f.group.find_last_of('/') + 1);
    xml += "      <Grid Name=\"frame_" + escape(name) + "\" GridType=\"Uniform\">\n";
    xml += "        <Time Value=\"" + number(f.time) + "\"/>\n";
    xml += "        <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" + n + "\" NodesPerElement=\"1\"/>\n";
    xml += "        <Geometry GeometryType=\"XYZ\">\n";
    xml += data_item("          ", n + " 3", f64, h5_name, f.group + "/position");
    xml += "        </Geometry>\n";
    xml += attribute("velocity", "Vector", n + " 3", f64, h5_name, f.group + "/velocity");
    xml += attribute("pressure", "Scalar", n, f64, h5_name, f.group + "/pressure");
    xml += attribute("kind", "Scalar", n, i8, h5_name, f.group + "/kind");
    for (const std::string& e : f.extra) xml += attribute(e, "Scalar", n, f64, h5_name, f.group + "/" + e);
    xml += "      </Grid>\n";
  }
  xml +=
      "    </Grid>\n"
      "  </Domain>\n"
      "</Xdmf>\n";
  return xml;
}

void write_atomically(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  std::FILE* file = std::fopen(tmp.c_str(), "wb");
  if (!file) throw IoError("cannot create xdmf file", tmp);
  const bool written = std::fwrite(text.data(), 1, text.size(), file) == text.size();
  const bool closed = std::fclose(file) == 0;
  if (!written || !closed) {
    std::remove(tmp.c_str());
    throw IoError("cannot write xdmf file", tmp);
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::remove(tmp.c_str());
    throw IoError("cannot rename xdmf file into place (" + ec.message() + ")", path);
  }
}

}  // namespace scc::io::xdmf
