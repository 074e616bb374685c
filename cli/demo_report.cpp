#include "demo_report.hpp"

#include <cstdlib>
#include <fstream>
#include <memory>
#include <sstream>

#include "granflow/io/atomic_file.hpp"
#include "granflow/io/error.hpp"

namespace granflow::cli {

void DemoReport::section(const std::string& title, const std::function<void(std::FILE*)>& print) {
  char* buffer = nullptr;
  std::size_t size = 0;
  std::FILE* out = open_memstream(&buffer, &size);
  if (!out) throw Error("demo: cannot buffer the report's text");
  print(out);
  std::fclose(out);
  const std::unique_ptr<char, decltype(&std::free)> owned(buffer, &std::free);
  std::string text(buffer, size);
  if (!title.empty()) std::printf("\n%s\n", title.c_str());
  std::fputs(text.c_str(), stdout);
  sections_.emplace_back(title, std::move(text));
}

std::string DemoReport::markdown(const std::string& heading, const std::string& provenance) const {
  std::ostringstream md;
  md << "# " << heading << "\n\n" << provenance << "\n";
  for (const auto& [title, text] : sections_) {
    md << "\n";
    if (!title.empty()) md << "## " << title << "\n\n";
    // Leading blank lines belong to the terminal layout, not to the block.
    std::size_t first = text.find_first_not_of('\n');
    md << "```\n" << (first == std::string::npos ? "" : text.substr(first)) << "```\n";
  }
  return md.str();
}

void replace_generated_block(const std::string& document_path, const std::string& name, const std::string& block) {
  std::ifstream in(document_path);
  if (!in) throw Error("demo: cannot read " + document_path);
  std::stringstream whole;
  whole << in.rdbuf();
  const std::string text = whole.str();
  const std::string begin_marker = "<!-- BEGIN GENERATED: " + name, end_marker = "<!-- END GENERATED -->";
  const std::size_t begin = text.find(begin_marker);
  const std::size_t body = begin == std::string::npos ? begin : text.find('\n', begin);
  const std::size_t end = body == std::string::npos ? body : text.find(end_marker, body);
  if (end == std::string::npos)
    throw Error("demo: " + document_path + " has no block '" + begin_marker + " ... " + end_marker + "'");
  const std::string updated = text.substr(0, body + 1) + block + text.substr(end);
  io::write_atomically(document_path, [&](const std::string& temporary) {
    std::ofstream out(temporary);
    out << updated;
    if (!out) throw Error("demo: cannot write " + document_path);
  });
}

}  // namespace granflow::cli
