// study_keys_markdown (engine/study/study_show.h): one Markdown row per key of the field lists,
// exactly the paths the reader knows (parameter_paths.h all_paths), with the defaults of a study
// that sets nothing, and "|" escaped inside cells. tests/scripts/test_readme_keys.py checks the
// table against the reader and the README.

#include "engine/study/study_show.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <sstream>
#include <string>
#include <vector>

#include "engine/study/parameter_paths.h"
#include "engine/study/study_parser.h"

namespace buckle::study {
namespace {

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// The cells of a row, split at the "|" that are not escaped.
std::vector<std::string> cells_of(const std::string& row) {
  std::vector<std::string> cells;
  std::string cell;
  for (std::size_t k = 0; k < row.size(); ++k) {
    if (row[k] == '\\' && k + 1 < row.size() && row[k + 1] == '|') {
      cell += '|';
      ++k;
    } else if (row[k] == '|') {
      cells.push_back(cell);
      cell.clear();
    } else {
      cell += row[k];
    }
  }
  cells.push_back(cell);
  return cells;
}

TEST(StudyKeysMarkdown, OneRowPerKeyTheReaderKnows) {
  const std::vector<std::string> lines = lines_of(study_keys_markdown());
  ASSERT_GE(lines.size(), 2u);
  EXPECT_EQ(lines[0], "| key | default | unit | description |");
  EXPECT_EQ(lines[1], "|---|---|---|---|");
  std::vector<std::string> keys;
  for (std::size_t k = 2; k < lines.size(); ++k) {
    const std::vector<std::string> cells = cells_of(lines[k]);
    ASSERT_EQ(cells.size(), 6u) << lines[k];  // "" | key | default | unit | description | ""
    EXPECT_EQ(cells.front(), "");
    EXPECT_EQ(cells.back(), "");
    const std::string key = cells[1];
    ASSERT_GE(key.size(), 4u);
    EXPECT_EQ(key.substr(0, 2), " `") << lines[k];
    keys.push_back(key.substr(2, key.size() - 4));
  }
  std::vector<std::string> paths = all_paths();
  std::vector<std::string> sorted_keys = keys;
  std::sort(sorted_keys.begin(), sorted_keys.end());
  std::sort(paths.begin(), paths.end());
  EXPECT_EQ(sorted_keys, paths);
  // In the order of the study file's tables, as buckle show prints them.
  EXPECT_EQ(keys.front(), "study.name");
  EXPECT_EQ(keys.back(), "evaluate.margins.gain");
}

TEST(StudyKeysMarkdown, DefaultsUnitsAndEscapedChoices) {
  const std::string table = study_keys_markdown();
  EXPECT_NE(table.find("| `model.nodes` | `35` | 1 | number of FE nodes N (N - 3 beam elements) |\n"),
            std::string::npos);
  EXPECT_NE(table.find("| `model.support_A.k_r_y` | `192.4` | N m/rad | rotational spring stiffness"), std::string::npos);
  EXPECT_NE(table.find("| `model.damping.model` | `\"modal\"` |  | damping matrix model (modal \\| rayleigh) |\n"),
            std::string::npos);
  EXPECT_NE(table.find("| `model.damping.allow_negative` | `false` |  |"), std::string::npos);
  EXPECT_NE(table.find("| `study.name` | `\"unnamed\"` |  |"), std::string::npos);  // not default_study()'s name
  EXPECT_NE(table.find("| `controller.schedule.design_loads_N` | `[0.0, 500.0, 1000.0, 1500.0, 2000.0, 2500.0, "
                       "3000.0, 3500.0]` | N |"),
            std::string::npos);
  // The defaults are the values of a file that sets nothing.
  const StudyDefinition empty = parse_study_text("", "empty.toml");
  EXPECT_EQ(empty.model.nodes, 35);
  EXPECT_EQ(empty.model.support_A.k_r_y, 192.4);
  EXPECT_EQ(empty.study.name, "unnamed");
}

}  // namespace
}  // namespace buckle::study
