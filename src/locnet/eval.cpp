// Evaluating LocNet on a labelled folder; the confusion matrix as text (plot draws it as a picture).
#include "anv1/locnet/eval.hpp"

#include "anv1/core/files.hpp"
#include "anv1/imageio.hpp"

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <cstdio>
#include <sstream>

namespace anv1::locnet {
namespace {

std::vector<std::string> split_csv_line(const std::string& line) {
  // labels.csv holds no quoted fields (file names and class names have no commas); a quote is refused
  // by the caller's column checks rather than parsed half-way.
  std::vector<std::string> out;
  std::string cur;
  for (char ch : line) {
    if (ch == ',') {
      out.push_back(cur);
      cur.clear();
    } else if (ch != '\r') {
      cur.push_back(ch);
    }
  }
  out.push_back(cur);
  for (auto& s : out) {
    auto b = s.find_first_not_of(" \t");
    auto e = s.find_last_not_of(" \t");
    s = b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
  }
  return out;
}

bool parse_int(const std::string& s, long& v) {
  if (s.empty()) return false;
  char* end = nullptr;
  v = std::strtol(s.c_str(), &end, 10);
  return end == s.c_str() + s.size();
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}


// labels.csv of a million images is about 40 MB.
constexpr std::uint64_t kMaxLabelsBytes = 256ULL << 20;

}  // namespace

std::vector<LabeledImage> read_labels(const std::filesystem::path& dir) {
  const auto path = dir / "labels.csv";
  std::string text;
  try {
    text = read_file(path, kMaxLabelsBytes);
  } catch (const FileError& e) {
    throw LabelsError(std::string(e.what()) + " (a folder of `anv1 dataset` holds a labels.csv)");
  }
  std::istringstream in(text);
  std::string line;
  std::vector<std::vector<std::string>> rows;
  std::vector<long> line_no;
  long n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    rows.push_back(split_csv_line(line));
    line_no.push_back(n);
  }
  if (rows.empty()) throw LabelsError("'" + path.string() + "' is empty");
  std::size_t file_col = 0, id_col = 1, start = 0;
  long name_col = -1;
  long probe = 0;
  if (rows[0].size() < 2 || !parse_int(rows[0][1], probe)) {  // a header row
    start = 1;
    bool have_file = false, have_id = false;
    for (std::size_t i = 0; i < rows[0].size(); ++i) {
      std::string h = lower(rows[0][i]);
      if (!have_file && (h == "file" || h == "filename" || h == "path" || h == "image")) { file_col = i; have_file = true; }
      else if (!have_id && (h == "class_id" || h == "class id" || h == "classid" || h == "id" || h == "label" || h == "class")) { id_col = i; have_id = true; }
      else if (h == "class_name" || h == "class name" || h == "name") name_col = static_cast<long>(i);
    }
    if (!have_file || !have_id)
      throw LabelsError("'" + path.string() + "': the header needs a 'file' and a 'class_id' column");
  }
  std::vector<LabeledImage> out;
  for (std::size_t r = start; r < rows.size(); ++r) {
    const auto& row = rows[r];
    const std::string where = "'" + path.string() + "' line " + std::to_string(line_no[r]);
    if (row.size() <= std::max(file_col, id_col) || (name_col >= 0 && row.size() <= static_cast<std::size_t>(name_col)))
      throw LabelsError(where + ": too few columns");
    long id = 0;
    if (!parse_int(row[id_col], id) || id < 0 || id >= kNumCells)
      throw LabelsError(where + ": class id '" + row[id_col] + "' is not an integer in 0..9");
    if (name_col >= 0 && row[static_cast<std::size_t>(name_col)] != kCellNames[static_cast<std::size_t>(id)])
      throw LabelsError(where + ": class name '" + row[static_cast<std::size_t>(name_col)] + "' disagrees with id " +
                        std::to_string(id) + " ('" + kCellNames[static_cast<std::size_t>(id)] + "')");
    if (row[file_col].empty()) throw LabelsError(where + ": empty file name");
    out.push_back({dir / row[file_col], static_cast<Cell>(id)});
  }
  return out;
}

ClassificationReport tally(const std::vector<Cell>& labels, const std::vector<Cell>& predicted) {
  if (labels.size() != predicted.size())
    throw std::invalid_argument("tally: " + std::to_string(labels.size()) + " labels but " +
                                std::to_string(predicted.size()) + " predictions");
  ClassificationReport e;
  for (std::size_t i = 0; i < labels.size(); ++i) {
    auto t = static_cast<std::size_t>(labels[i]), p = static_cast<std::size_t>(predicted[i]);
    e.confusion[t][p]++;
    e.support[t]++;
    if (t == p) e.correct++;
  }
  e.total = static_cast<long>(labels.size());
  e.accuracy = e.total > 0 ? static_cast<double>(e.correct) / static_cast<double>(e.total) : 0.0;
  for (std::size_t c = 0; c < static_cast<std::size_t>(kNumCells); ++c)
    e.per_class_accuracy[c] = e.support[c] > 0 ? static_cast<double>(e.confusion[c][c]) / static_cast<double>(e.support[c]) : -1.0;
  return e;
}

ClassificationReport evaluate(LocNet& net, const std::vector<LabeledImage>& items, int batch,
                    const std::function<void(long)>& progress) {
  if (batch < 1) throw std::invalid_argument("evaluate: batch must be >= 1, got " + std::to_string(batch));
  std::vector<Cell> labels, predicted;
  labels.reserve(items.size());
  predicted.reserve(items.size());
  std::vector<Image> images;
  for (std::size_t i = 0; i < items.size(); i += static_cast<std::size_t>(batch)) {
    images.clear();
    std::size_t end = std::min(items.size(), i + static_cast<std::size_t>(batch));
    for (std::size_t k = i; k < end; ++k) {
      images.push_back(read_image(items[k].file));
      labels.push_back(items[k].label);
    }
    for (const auto& p : net.classify(images)) predicted.push_back(p.cell);
    if (progress) progress(static_cast<long>(predicted.size()));
  }
  return tally(labels, predicted);
}

std::string confusion_text(const ClassificationReport& e) {
  std::ostringstream os;
  char buf[64];
  std::snprintf(buf, sizeof buf, "accuracy %.4f (%ld/%ld)\n", e.accuracy, e.correct, e.total);
  os << buf << "rows: true class, columns: predicted class\n";
  const int name_w = 14, col_w = 6;
  std::snprintf(buf, sizeof buf, "%-*s", name_w, "");
  os << buf;
  // Column headers: TL TC TR L C R BL BC BR none.
  for (const char* s : kCellShortNames) {
    std::snprintf(buf, sizeof buf, "%*s", col_w, s);
    os << buf;
  }
  os << "   recall\n";
  for (int t = 0; t < kNumCells; ++t) {
    std::snprintf(buf, sizeof buf, "%-*s", name_w, kCellNames[static_cast<std::size_t>(t)]);
    os << buf;
    for (int p = 0; p < kNumCells; ++p) {
      std::snprintf(buf, sizeof buf, "%*ld", col_w, e.confusion[static_cast<std::size_t>(t)][static_cast<std::size_t>(p)]);
      os << buf;
    }
    double r = e.per_class_accuracy[static_cast<std::size_t>(t)];
    if (r < 0)
      std::snprintf(buf, sizeof buf, "   -\n");
    else
      std::snprintf(buf, sizeof buf, "   %.4f\n", r);
    os << buf;
  }
  return os.str();
}

}  // namespace anv1::locnet
