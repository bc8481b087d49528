#pragma once
// User text (labels, titles) as a cell of a CSV or Markdown table: quoted or escaped so that
// no comma, quote, pipe or line break of it can split or add a row.

#include <string>
#include <string_view>

namespace enmpc::sim {

// An RFC 4180 field: as is if it holds none of , " CR LF, else in double quotes with every
// " doubled. (Line breaks stay inside the quotes, as the RFC allows.)
std::string csv_field(std::string_view text);

// A field of user text (a label, a failure message): csv_field, but a text a spreadsheet
// would run as a formula (one beginning with = + - @, a tab or a carriage return) gets a
// leading ' so that it stays text (OWASP, "CSV Injection"). Numbers go through csv_field.
std::string csv_text(std::string_view text);

// A GitHub-flavoured Markdown table cell: | and \ and the inline markup characters
// ` * _ [ ] < > # escaped with a backslash, line breaks as <br>, other control characters
// (C0, DEL, C1) as spaces.
std::string markdown_cell(std::string_view text);

}  // namespace enmpc::sim
