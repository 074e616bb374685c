#pragma once
// What the demo prints, kept for the generated documents: every block of text it writes to the
// terminal is also a section of the markdown report (`granflow demo --report docs/validation.md`),
// so the tables in the repository are the ones the demo printed, never retyped.
#include <cstdio>
#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace granflow::cli {

class DemoReport {
 public:
  // print(out) writes a block of text; it goes to stdout (after "\n" + title + "\n" when the
  // title is not empty) and is kept as a section.
  void section(const std::string& title, const std::function<void(std::FILE*)>& print);
  // The markdown document: a heading, the provenance line, each section as a fenced block.
  std::string markdown(const std::string& heading, const std::string& provenance) const;

 private:
  std::vector<std::pair<std::string, std::string>> sections_;  // (title, text)
};

// Replaces the lines between "<!-- BEGIN GENERATED: NAME" and "<!-- END GENERATED -->" of a
// document (e.g. the README) with block, atomically; throws granflow::Error naming the document
// when it has no such markers.
void replace_generated_block(const std::string& document_path, const std::string& name, const std::string& block);

}  // namespace granflow::cli
