#include "client/eval/paper_tables.h"

#include <algorithm>
#include <cstdlib>
#include <iostream>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "absl/strings/strip.h"
#include "client/eval/sym_eval_data.h"

namespace symbolizer::eval {

const PaperTables& PaperTables::Embedded() {
  static const PaperTables* const tables = [] {
    absl::StatusOr<PaperTables> parsed = Parse(data::EmbeddedFile("paper_tables.tsv"));
    if (!parsed.ok()) {
      std::cerr << "client/eval/data/paper_tables.tsv: " << parsed.status().message() << "\n";
      std::abort();
    }
    return new PaperTables(std::move(*parsed));
  }();
  return *tables;
}

absl::StatusOr<PaperTables> PaperTables::Parse(absl::string_view tsv) {
  PaperTables tables;
  int line_number = 0;
  for (absl::string_view line : absl::StrSplit(tsv, '\n')) {
    ++line_number;
    line = absl::StripSuffix(line, "\r");
    if (absl::StripAsciiWhitespace(line).empty() || absl::StartsWith(line, "#")) continue;
    const std::vector<std::string> fields = absl::StrSplit(line, '\t');
    PaperCell cell;
    if (fields.size() != 5 || !absl::SimpleAtoi(fields[0], &cell.table) ||
        (fields[4] != "hosted-vlm" && fields[4] != "vilain-outputs")) {
      return absl::InvalidArgumentError(absl::StrCat(
          "line ", line_number,
          ": expected 'table<TAB>row<TAB>column<TAB>figure<TAB>hosted-vlm|vilain-outputs'"));
    }
    cell.row = fields[1];
    cell.column = fields[2];
    cell.figure = fields[3];
    cell.hosted_vlm = fields[4] == "hosted-vlm";
    tables.cells_.push_back(std::move(cell));
  }
  return tables;
}

const PaperCell* PaperTables::Find(int table, absl::string_view row,
                                   absl::string_view column) const {
  for (const PaperCell& c : cells_) {
    if (c.table == table && c.row == row && c.column == column) return &c;
  }
  return nullptr;
}

std::vector<std::string> PaperTables::Columns(int table) const {
  std::vector<std::string> columns;
  for (const PaperCell& c : cells_) {
    if (c.table == table && std::find(columns.begin(), columns.end(), c.column) == columns.end()) {
      columns.push_back(c.column);
    }
  }
  return columns;
}

std::string PaperTables::Markdown(int table, const std::vector<std::string>& this_run_headers,
                                  const std::vector<PaperRow>& rows) const {
  const std::vector<std::string> columns = Columns(table);
  std::vector<std::string> headers = {"row"};
  headers.insert(headers.end(), this_run_headers.begin(), this_run_headers.end());
  for (const std::string& c : columns) headers.push_back(absl::StrCat(c, ": ours / paper"));
  std::string out = absl::StrCat("| ", absl::StrJoin(headers, " | "), " |\n|");
  for (size_t i = 0; i < headers.size(); ++i) absl::StrAppend(&out, "---|");
  absl::StrAppend(&out, "\n");
  for (const PaperRow& row : rows) {
    std::vector<std::string> cells = {row.row};
    cells.insert(cells.end(), row.this_run.begin(), row.this_run.end());
    for (const std::string& column : columns) {
      const PaperCell* paper = Find(table, row.row, column);
      const auto found = row.ours.find(column);
      const std::string* ours = found == row.ours.end() ? nullptr : &found->second;
      if (paper == nullptr || !paper->reported()) {
        cells.push_back(ours != nullptr ? absl::StrCat(*ours, " / not in the paper")
                                        : "not in the paper");
      } else if (ours != nullptr) {
        cells.push_back(absl::StrCat(*ours, " / ", paper->figure));
      } else if (paper->hosted_vlm) {
        cells.push_back(absl::StrCat("n/r (hosted VLM) / ", paper->figure));
      } else {
        cells.push_back(absl::StrCat("`eval prodg --outputs` / ", paper->figure));
      }
    }
    absl::StrAppend(&out, "| ", absl::StrJoin(cells, " | "), " |\n");
  }
  return out;
}

std::string ProdgPaperRow(absl::string_view domain_folder) {
  if (domain_folder == "blocksworld") return "ProDG Blocks";
  if (domain_folder == "cooking") return "ProDG Cooking";
  if (domain_folder == "hanoi") return "ProDG Hanoi";
  return absl::StrCat("ProDG ", domain_folder);
}

}  // namespace symbolizer::eval
