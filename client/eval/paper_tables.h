// The paper's reported figures (SYMBOLIZER, Tables 1-6), so every paper-shaped table the harness
// writes prints the paper's figure beside ours. The figures live in one data file,
// client/eval/data/paper_tables.tsv (one cell per line: table, row, column, figure, and whether
// the cell can be reproduced here), which CMake embeds into the build (sym_eval_data), so
// the build tree and an installed binary print the same figures without locating a file.
#ifndef SYMBOLIZER_CLIENT_EVAL_PAPER_TABLES_H_
#define SYMBOLIZER_CLIENT_EVAL_PAPER_TABLES_H_

#include <map>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"

namespace symbolizer::eval {

struct PaperCell {
  int table = 0;
  std::string row;     // "ProDG Blocks", "Blocksworld Simple", ...
  std::string column;  // the paper's header, e.g. "ViLaIn GPT-4†, no retry"
  std::string figure;  // as printed; "---" when the paper reports nothing
  // True when the figure needs a hosted VLM (Gemini, Mistral, GPT-4 prompting, ViPlan's models);
  // false for ViLaIn's GPT-4 columns, whose published outputs `eval prodg --outputs` scores.
  bool hosted_vlm = true;

  bool reported() const { return figure != "---"; }
};

// One row of a paper-shaped table: this run's own cells, and our figures for the paper's columns
// this run measured.
struct PaperRow {
  std::string row;                          // the paper's row
  std::vector<std::string> this_run;        // leading cells: this run's own columns
  std::map<std::string, std::string> ours;  // paper column -> our figure
};

class PaperTables {
 public:
  // The embedded data file, parsed once (a malformed file is a build defect: it aborts).
  static const PaperTables& Embedded();
  // INVALID_ARGUMENT naming the line for a line without five tab-separated fields, a table that
  // is not a number, or an unknown `here` value.
  static absl::StatusOr<PaperTables> Parse(absl::string_view tsv);

  // nullptr when the paper has no such cell.
  const PaperCell* Find(int table, absl::string_view row, absl::string_view column) const;
  // The columns of `table`, in the paper's order.
  std::vector<std::string> Columns(int table) const;
  const std::vector<PaperCell>& cells() const { return cells_; }

  // A markdown table in the paper's shape: one line per row, the `this_run_headers` columns
  // first, then one column per paper column whose cell reads "ours / paper": ours is the
  // figure PaperRow::ours gives, else "n/r (hosted VLM)" for a cell needing a hosted VLM, or
  // "`eval prodg --outputs`" for a ViLaIn GPT-4 cell this run did not score; a cell the paper
  // does not report reads "not in the paper" unless we measured it.
  std::string Markdown(int table, const std::vector<std::string>& this_run_headers,
                       const std::vector<PaperRow>& rows) const;

 private:
  std::vector<PaperCell> cells_;
};

// The paper's row for a ProDG domain folder: "ProDG Blocks", "ProDG Cooking", "ProDG Hanoi";
// "ProDG <folder>" (a row the paper does not have) for any other folder.
std::string ProdgPaperRow(absl::string_view domain_folder);

}  // namespace symbolizer::eval

#endif  // SYMBOLIZER_CLIENT_EVAL_PAPER_TABLES_H_
