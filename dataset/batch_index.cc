#include "dataset/batch_index.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "dataset/internal/atomic_file.h"

namespace trigrasp::dataset {
namespace {

std::string Quote(const std::string& field) {
  if (field.find_first_of(",\"\r\n") == std::string::npos) return field;
  std::string out = "\"";
  for (char c : field) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

std::string Number(double v, const char* format) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), format, v);
  return buf;
}

// Splits one CSV record (which may span lines inside quotes) from `in`; false at the end.
bool ReadRecord(std::istream& in, std::vector<std::string>* fields, int* line) {
  fields->clear();
  std::string field;
  bool quoted = false, any = false;
  for (int c; (c = in.get()) != EOF;) {
    any = true;
    if (quoted) {
      if (c == '"') {
        if (in.peek() == '"') {
          field += '"';
          in.get();
        } else {
          quoted = false;
        }
      } else {
        if (c == '\n') ++*line;
        field += static_cast<char>(c);
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      fields->push_back(field);
      field.clear();
    } else if (c == '\n') {
      ++*line;
      break;
    } else if (c != '\r') {
      field += static_cast<char>(c);
    }
  }
  if (!any) return false;
  fields->push_back(field);
  return true;
}

}  // namespace

bool IndexRow::SameOutcome(const IndexRow& o) const {
  return index == o.index && object == o.object && scale == o.scale && hand == o.hand &&
         status == o.status && num_grasps == o.num_grasps && reason == o.reason && file == o.file;
}

void WriteIndex(const std::string& path, const std::vector<IndexRow>& unsorted) {
  std::vector<IndexRow> rows = unsorted;
  std::stable_sort(rows.begin(), rows.end(),
                   [](const IndexRow& a, const IndexRow& b) { return a.index < b.index; });
  std::string text = std::string(kIndexHeader) + "\n";
  for (const IndexRow& r : rows) {
    text += std::to_string(r.index) + "," + Quote(r.object) + "," + Number(r.scale, "%.17g") + "," +
            Quote(r.hand) + "," + Quote(r.status) + "," + std::to_string(r.num_grasps) + "," +
            Quote(r.reason) + "," + Quote(r.file) + "," + Number(r.time_s, "%.3f") + "\n";
  }
  internal::WriteTextAtomically(path, text);
}

std::vector<IndexRow> ReadIndex(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::invalid_argument("cannot read index '" + path + "': " + std::strerror(errno));
  std::vector<std::string> f;
  int line = 1;
  if (!ReadRecord(in, &f, &line)) throw std::invalid_argument("index '" + path + "' is empty");
  std::string header;
  for (size_t i = 0; i < f.size(); ++i) header += (i ? "," : "") + f[i];
  if (header != kIndexHeader) {
    throw std::invalid_argument("index '" + path + "': header is not '" + kIndexHeader + "'");
  }
  std::vector<IndexRow> rows;
  for (int start = line; ReadRecord(in, &f, &line); start = line) {
    const std::string where = path + ":" + std::to_string(start) + ": ";
    if (f.size() == 1 && f[0].empty()) continue;  // a trailing empty line
    if (f.size() != 9) {
      throw std::invalid_argument(where + std::to_string(f.size()) + " fields, expected 9");
    }
    IndexRow r;
    try {
      size_t used = 0;
      r.index = std::stoi(f[0], &used);
      if (used != f[0].size()) throw std::invalid_argument(f[0]);
      r.scale = std::stod(f[2]);
      r.num_grasps = std::stoi(f[5]);
      r.time_s = std::stod(f[8]);
    } catch (const std::exception&) {
      throw std::invalid_argument(where + "index, scale, num_grasps and time_s must be numbers");
    }
    r.object = f[1];
    r.hand = f[3];
    r.status = f[4];
    r.reason = f[6];
    r.file = f[7];
    rows.push_back(r);
  }
  return rows;
}

}  // namespace trigrasp::dataset
