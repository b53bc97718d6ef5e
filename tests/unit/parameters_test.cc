// Scene parameters (core/parameters.h): reading .prm and .json scenes against a schema, defaults,
// validation with file/line/key in the message, --set overrides, the parameter reference in its
// three formats, and split_trimmed.
#include "tests/unit/test_support.h"
#include "core/parameters.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "core/error.h"

using namespace geohazard::core;

namespace {

/// One key of every type, nested sections and a top-level key.
ParameterSchema demo_schema() {
  ParameterSchema s;
  s.add_text("", "title", "untitled", "scene title");
  s.add_real("solver", "tolerance", 1e-6, 0, 1, "-", "relative tolerance");
  s.add_integer("solver", "max_iterations", 100, 1, 1000, "iteration limit");
  s.add_bool("solver", "verbose", false, "print every iteration");
  s.add_selection("solver", "method", "cg", "cg|gmres|direct", "linear solver");
  s.add_real("solver.preconditioner", "relaxation", 1.2, 0, 2, "-", "SSOR relaxation omega");
  s.add_multiple_selection("output", "fields", "pressure", "pressure|velocity|density",
                           "fields written");
  s.add_text("output", "prefix", "run", "file name prefix");
  s.add_tuples("geometry", "boxes", "0,0,1,1", 4, "m", "boxes x0,y0,x1,y1");
  s.add_real("geometry", "gravity", 9.81, 0, 100, "m/s2", "gravity magnitude");
  return s;
}

/// A fresh directory per test, so tests never see each other's files.
std::string test_dir() {
  const auto* info = testing::UnitTest::GetInstance()->current_test_info();
  const std::string dir =
      testing::TempDir() + "/parameters_test/" + info->test_suite_name() + "." + info->name();
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

std::string write(const std::string& path, const std::string& content) {
  std::ofstream(path) << content;
  return path;
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

using geohazard::testing_support::input_error_message;

const char* const demo_prm =
    "# a demo scene\n"
    "set title = demo\n"
    "subsection solver\n"
    "  set tolerance = 1e-8\n"
    "  set method    = gmres\n"
    "  subsection preconditioner\n"
    "    set relaxation = 1.5\n"
    "  end\n"
    "end\n"
    "subsection output\n"
    "  set fields = velocity, density\n"
    "end\n"
    "subsection geometry\n"
    "  set boxes = 0, 0, 2, 1; 2, 0, 3, 0.5\n"
    "end\n";

void expect_demo_values(const Parameters& p) {
  EXPECT_EQ(p.text("title"), "demo");
  // 1e-8 is parsed by std::stod from the text that was written: exact.
  EXPECT_EQ(p.real("solver.tolerance"), 1e-8);
  EXPECT_EQ(p.text("solver.method"), "gmres");
  EXPECT_EQ(p.real("solver.preconditioner.relaxation"), 1.5);
  EXPECT_EQ(p.list("output.fields"), (std::vector<std::string>{"velocity", "density"}));
  EXPECT_EQ(p.tuples("geometry.boxes"),
            (std::vector<std::vector<double>>{{0, 0, 2, 1}, {2, 0, 3, 0.5}}));
  // Keys the file does not set keep the schema defaults.
  EXPECT_EQ(p.integer("solver.max_iterations"), 100);
  EXPECT_FALSE(p.boolean("solver.verbose"));
  EXPECT_EQ(p.text("output.prefix"), "run");
  EXPECT_EQ(p.real("geometry.gravity"), 9.81);
}

}  // namespace

TEST(Parameters, ReadsPrmAndAppliesDefaults) {
  const std::string file = write(test_dir() + "/demo.prm", demo_prm);
  const Parameters p = read_scene(demo_schema(), file, {});
  EXPECT_EQ(p.source_file(), file);
  expect_demo_values(p);
  // Every declared key is resolved, and nothing else.
  const auto schema = demo_schema();
  EXPECT_EQ(p.values().size(), schema.entries().size());
  for (const auto& e : schema.entries()) EXPECT_TRUE(p.has(e.path())) << e.path();
}

TEST(Parameters, UnsetKeysTakeTheirDefaultsAndASceneSettingNothingIsAnError) {
  const std::string file = write(test_dir() + "/one.prm", "# only the title\nset title = demo\n");
  const auto schema = demo_schema();
  const Parameters p = read_scene(schema, file, {});
  EXPECT_EQ(p.text("title"), "demo");
  for (const auto& e : schema.entries())
    if (e.path() != "title") EXPECT_EQ(p.text(e.path()), e.default_value) << e.path();
  // A file that sets nothing is more likely a wrong file than a wish for every default.
  const std::string empty = write(test_dir() + "/empty.prm", "# nothing set\n");
  EXPECT_THROW(read_scene(schema, empty, {}), InputError);
  // The real default is stored with 17 digits, so it reads back as the same double.
  EXPECT_EQ(p.real("solver.tolerance"), 1e-6);
  EXPECT_EQ(p.real("solver.preconditioner.relaxation"), 1.2);
}

TEST(Parameters, JsonSceneGivesTheSameValuesAsPrm) {
  const std::string dir = test_dir();
  const std::string json = write(dir + "/demo.json", R"({
    "title": "demo",
    "solver": {"tolerance": "1e-8", "method": "gmres",
               "preconditioner": {"relaxation": "1.5"}},
    "output": {"fields": "velocity, density"},
    "geometry": {"boxes": "0, 0, 2, 1; 2, 0, 3, 0.5"}
  })");
  const Parameters from_json = read_scene(demo_schema(), json, {});
  expect_demo_values(from_json);
  const Parameters from_prm = read_scene(demo_schema(), write(dir + "/demo.prm", demo_prm), {});
  // JSON numbers and booleans stand for their text.
  const Parameters typed =
      read_scene(demo_schema(),
                 write(dir + "/typed.json",
                       R"({"solver": {"tolerance": 1e-8, "max_iterations": 7, "verbose": true}})"),
                 {});
  EXPECT_EQ(typed.real("solver.tolerance"), 1e-8);
  EXPECT_EQ(typed.integer("solver.max_iterations"), 7);
  EXPECT_TRUE(typed.boolean("solver.verbose"));
  for (const auto& [key, value] : from_prm.values()) {
    // Values are compared as what the code reads, so "1e-8" and "1e-08" would both pass.
    EXPECT_EQ(from_json.text(key), value) << key;
  }
}

TEST(Parameters, RangeViolationNamesFileAndLine) {
  // Line 3 holds the bad value: tolerance must lie in [0, 1].
  const std::string file =
      write(test_dir() + "/range.prm",
            "subsection solver\n  set method = cg\n  set tolerance = 2\nend\n");
  const std::string m = input_error_message([&] { read_scene(demo_schema(), file, {}); });
  EXPECT_NE(m.find(file), std::string::npos) << m;
  // deal.II writes "Line <3> of file <...>".
  EXPECT_TRUE(lower(m).find("line 3") != std::string::npos ||
              lower(m).find("line <3>") != std::string::npos)
      << m;
  EXPECT_NE(m.find("tolerance"), std::string::npos) << m;
}

TEST(Parameters, IntegerSelectionAndTupleViolationsThrow) {
  const std::string dir = test_dir();
  const auto schema = demo_schema();
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"int_range.prm", "subsection solver\n  set max_iterations = 0\nend\n"},
      {"int_text.prm", "subsection solver\n  set max_iterations = 1.5\nend\n"},
      {"bool.prm", "subsection solver\n  set verbose = maybe\nend\n"},
      {"selection.prm", "subsection solver\n  set method = lu\nend\n"},
      {"multiple.prm", "subsection output\n  set fields = pressure, stress\nend\n"},
      {"tuple_size.prm", "subsection geometry\n  set boxes = 0, 0, 1\nend\n"},
      {"tuple_text.prm", "subsection geometry\n  set boxes = 0, 0, 1, x\nend\n"},
      {"nested_range.prm",
       "subsection solver\n  subsection preconditioner\n    set relaxation = -1\n  end\nend\n"},
  };
  for (const auto& [name, content] : bad) {
    const std::string file = write(dir + "/" + name, content);
    const std::string m = input_error_message([&] { read_scene(schema, file, {}); });
    EXPECT_NE(m.find(file), std::string::npos) << name << ": " << m;
  }
}

TEST(Parameters, UnknownKeyAndSubsectionAreErrorsNamingThem) {
  const std::string dir = test_dir();
  const std::string key_file =
      write(dir + "/key.prm", "subsection solver\n  set tolerence = 1e-3\nend\n");
  const std::string m1 = input_error_message([&] { read_scene(demo_schema(), key_file, {}); });
  EXPECT_NE(m1.find(key_file), std::string::npos) << m1;
  EXPECT_NE(m1.find("tolerence"), std::string::npos) << m1;

  const std::string section_file =
      write(dir + "/section.prm", "subsection solverr\n  set tolerance = 1e-3\nend\n");
  const std::string m2 = input_error_message([&] { read_scene(demo_schema(), section_file, {}); });
  EXPECT_NE(m2.find(section_file), std::string::npos) << m2;
  EXPECT_NE(m2.find("solverr"), std::string::npos) << m2;

  const std::string json_file = write(dir + "/key.json", R"({"solver": {"tolerence": "1e-3"}})");
  const std::string m3 = input_error_message([&] { read_scene(demo_schema(), json_file, {}); });
  EXPECT_NE(m3.find(json_file), std::string::npos) << m3;
  EXPECT_NE(m3.find("tolerence"), std::string::npos) << m3;
}

TEST(Parameters, MissingFileAndUnknownExtensionAreInputErrors) {
  const std::string dir = test_dir();
  const std::string missing = dir + "/missing.prm";
  EXPECT_NE(input_error_message([&] { read_scene(demo_schema(), missing, {}); }).find(missing),
            std::string::npos);
  const std::string txt = write(dir + "/scene.txt", "set title = x\n");
  EXPECT_NE(input_error_message([&] { read_scene(demo_schema(), txt, {}); }).find(txt),
            std::string::npos);
}

TEST(Parameters, OverridesApplyAfterTheFileAndAreValidated) {
  const std::string file = write(test_dir() + "/demo.prm", demo_prm);
  const auto schema = demo_schema();
  const Parameters p =
      read_scene(schema, file,
                 {"solver.tolerance=0.5", " solver.max_iterations = 7 ", "solver.verbose=true",
                  "solver.preconditioner.relaxation=0.25", "output.fields=pressure",
                  "geometry.boxes=1,2,3,4", "title=from the command line"});
  EXPECT_EQ(p.real("solver.tolerance"), 0.5);  // overrides the file's 1e-8
  EXPECT_EQ(p.integer("solver.max_iterations"), 7);
  EXPECT_TRUE(p.boolean("solver.verbose"));
  EXPECT_EQ(p.real("solver.preconditioner.relaxation"), 0.25);
  EXPECT_EQ(p.list("output.fields"), std::vector<std::string>{"pressure"});
  EXPECT_EQ(p.tuples("geometry.boxes"), (std::vector<std::vector<double>>{{1, 2, 3, 4}}));
  EXPECT_EQ(p.text("title"), "from the command line");
  EXPECT_EQ(p.text("solver.method"), "gmres");  // untouched keys keep the file's value

  // Out of range, not in the selection, wrong tuple size: the message names the key and the
  // allowed values.
  for (const std::string o : {"solver.tolerance=5", "solver.method=lu", "geometry.boxes=1,2,3"}) {
    const std::string m = input_error_message([&] { read_scene(schema, file, {o}); });
    const std::string key = o.substr(0, o.find('='));
    EXPECT_NE(m.find(key), std::string::npos) << m;
    EXPECT_NE(m.find(schema.find(key)->allowed()), std::string::npos) << m;
  }
  const std::string m1 = input_error_message([&] { read_scene(schema, file, {"solver.nope=1"}); });
  EXPECT_NE(m1.find("solver.nope"), std::string::npos) << m1;
  const std::string m2 =
      input_error_message([&] { read_scene(schema, file, {"solver.tolerance"}); });
  EXPECT_NE(m2.find("solver.tolerance"), std::string::npos) << m2;
}

TEST(Parameters, AccessorsOfTheResolvedValues) {
  Parameters p("inline", {{"a.list", " x , y,z "},
                          {"a.empty", ""},
                          {"a.flag", "yes"},
                          {"a.tuples", " 1, 2; 3 ,4.5 "},
                          {"a.n", "-42"}});
  EXPECT_EQ(p.list("a.list"), (std::vector<std::string>{"x", "y", "z"}));
  EXPECT_TRUE(p.list("a.empty").empty());
  EXPECT_TRUE(p.boolean("a.flag"));
  EXPECT_EQ(p.integer("a.n"), -42);
  EXPECT_EQ(p.tuples("a.tuples"), (std::vector<std::vector<double>>{{1, 2}, {3, 4.5}}));
  EXPECT_THROW(p.text("a.undeclared"), std::logic_error);
  p.set("a.n", "5");
  EXPECT_EQ(p.integer("a.n"), 5);
  // to_json nests the sections.
  const auto j = nlohmann::json::parse(p.to_json());
  EXPECT_EQ(j["a"]["n"], "5");
  EXPECT_EQ(j["a"]["list"], " x , y,z ");
}

TEST(Parameters, DeclaringAKeyTwiceIsAProgrammingError) {
  ParameterSchema s;
  s.add_real("a", "x", 1, 0, 2, "m", "x");
  EXPECT_THROW(s.add_integer("a", "x", 1, 0, 2, "x"), std::logic_error);
  EXPECT_NE(s.find("a.x"), nullptr);
  EXPECT_EQ(s.find("a.y"), nullptr);
}

TEST(Parameters, DescribeListsEveryKeyInEveryFormat) {
  const auto schema = demo_schema();

  const std::string md = describe_parameters(schema, "markdown");
  auto cell = [](std::string text) {  // a '|' inside a table cell is written as "\|"
    std::string out;
    for (char ch : text) out += ch == '|' ? std::string("\\|") : std::string(1, ch);
    return out;
  };
  for (const auto& e : schema.entries()) {
    const std::string row =
        "| `" + e.key + "` | `" + e.default_value + "` | " + cell(e.allowed()) + " |";
    EXPECT_NE(md.find(row), std::string::npos) << e.path();
    const std::string heading = e.section.empty() ? "(top level)" : "`" + e.section + "`";
    EXPECT_NE(md.find("## " + heading), std::string::npos) << e.path();
  }

  // Every table row has exactly five cells: six '|' that are not escaped.
  std::istringstream lines(md);
  std::size_t n_rows = 0;
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("| `", 0) != 0) continue;
    ++n_rows;
    int bars = 0;
    for (std::size_t k = 0; k < line.size(); ++k)
      bars += line[k] == '|' && (k == 0 || line[k - 1] != '\\');
    EXPECT_EQ(bars, 6) << line;
  }
  EXPECT_EQ(n_rows, schema.entries().size());

  const auto json = nlohmann::json::parse(describe_parameters(schema, "json"));
  ASSERT_TRUE(json.is_array());
  std::set<std::string> listed;
  for (const auto& item : json) {
    const auto* e = schema.find(item["key"].get<std::string>());
    ASSERT_NE(e, nullptr) << item.dump();
    EXPECT_EQ(item["default"], e->default_value);
    EXPECT_EQ(item["allowed"], e->allowed());
    EXPECT_EQ(item["unit"], e->unit);
    EXPECT_EQ(item["meaning"], e->doc);
    listed.insert(e->path());
  }
  EXPECT_EQ(listed.size(), schema.entries().size());

  // The prm reference is itself a valid scene that sets every key to its default.
  const std::string prm = describe_parameters(schema, "prm");
  for (const auto& e : schema.entries())
    EXPECT_NE(prm.find("set " + e.key + " = " + e.default_value + "\n"), std::string::npos)
        << e.path();
  const std::string file = write(test_dir() + "/reference.prm", prm);
  const Parameters p = read_scene(schema, file, {});
  for (const auto& e : schema.entries()) EXPECT_EQ(p.text(e.path()), e.default_value) << e.path();
}

TEST(Parameters, AllowedDescribesTheValidator) {
  const auto s = demo_schema();
  EXPECT_EQ(s.find("solver.tolerance")->allowed(), "[0, 1]");
  EXPECT_EQ(s.find("solver.max_iterations")->allowed(), "[1, 1000]");
  EXPECT_EQ(s.find("solver.method")->allowed(), "cg|gmres|direct");
  EXPECT_EQ(s.find("solver.verbose")->allowed(), "true|false");
  ParameterSchema open;
  open.add_real("a", "x", 0, -std::numeric_limits<double>::infinity(),
                std::numeric_limits<double>::infinity(), "m", "unbounded");
  EXPECT_EQ(open.find("a.x")->allowed(), "[-inf, inf]");
}

TEST(SplitTrimmed, EdgeCases) {
  using V = std::vector<std::string>;
  EXPECT_EQ(split_trimmed("", ','), V{});
  EXPECT_EQ(split_trimmed("   \t\n", ','), V{});
  EXPECT_EQ(split_trimmed("a", ','), V{"a"});
  EXPECT_EQ(split_trimmed(" a , b ,c ", ','), (V{"a", "b", "c"}));
  EXPECT_EQ(split_trimmed("\ta\r\n,\tb\n", ','), (V{"a", "b"}));
  // Empty items are kept where they are, so that the item count is separators + 1.
  EXPECT_EQ(split_trimmed("a,,b", ','), (V{"a", "", "b"}));
  EXPECT_EQ(split_trimmed("a,", ','), (V{"a", ""}));
  EXPECT_EQ(split_trimmed(",a", ','), (V{"", "a"}));
  EXPECT_EQ(split_trimmed(",", ','), (V{"", ""}));
  EXPECT_EQ(split_trimmed("a, b", ';'), V{"a, b"});
  EXPECT_EQ(split_trimmed("1,2; 3,4", ';'), (V{"1,2", "3,4"}));
  EXPECT_EQ(split_trimmed("sph.water.density", '.'), (V{"sph", "water", "density"}));
}

namespace {
/// A body with a material list: each named material gets a section of the law keys.
ParameterSchema material_schema() {
  ParameterSchema s;
  s.add_real("soil", "density", 2000, 1, 1e5, "kg/m3", "density");
  s.add_real("soil", "friction_angle", 30, 0, 70, "deg", "friction angle");
  s.add_real("soil", "alpha", 0.1, 0, 10, "-", "artificial viscosity (a body key)");
  s.add_text("soil", "materials", "", "material names");
  s.add_named_sections("soil.materials", "soil", {"density", "friction_angle"});
  return s;
}
}  // namespace

TEST(Parameters, NamedSectionsTakeTheBodyValuesAsDefaults) {
  const std::string dir = test_dir();
  const std::string prm = write(dir + "/m.prm",
                                "subsection soil\n"
                                "  set friction_angle = 25\n"
                                "  set materials = waste, cover\n"
                                "  subsection cover\n"
                                "    set density = 1800\n"
                                "  end\n"
                                "end\n");
  const Parameters p = read_scene(material_schema(), prm, {"soil.waste.density=1200"});
  EXPECT_EQ(p.real("soil.waste.density"), 1200);  // from --set
  EXPECT_EQ(p.real("soil.cover.density"), 1800);  // from its block
  // Not set in either block: the body's value (25), not the declared default (30).
  EXPECT_EQ(p.real("soil.waste.friction_angle"), 25);
  EXPECT_EQ(p.real("soil.cover.friction_angle"), 25);
  EXPECT_FALSE(p.has("soil.cover.alpha"));  // body keys are not copied
  // The same scene as JSON reads the same.
  const std::string json = write(dir + "/m.json",
                                 R"({"soil": {"friction_angle": 25, "materials": "waste, cover",)"
                                 R"( "cover": {"density": 1800}}})");
  const Parameters q = read_scene(material_schema(), json, {"soil.waste.density=1200"});
  EXPECT_EQ(q.values(), p.values());
}

TEST(Parameters, NamedSectionsStayStrict) {
  const std::string dir = test_dir();
  auto error = [&](const std::string& name, const std::string& body) {
    const std::string f = write(dir + "/" + name, body);
    return input_error_message([&] { read_scene(material_schema(), f, {}); });
  };
  // A key unknown inside a material block is still an error with its line.
  const std::string m1 = error("key.prm",
                               "subsection soil\n  set materials = waste\n  subsection waste\n"
                               "    set alpha = 1\n  end\nend\n");
  EXPECT_NE(m1.find("alpha"), std::string::npos) << m1;
  EXPECT_NE(m1.find("4"), std::string::npos) << m1;
  // A block for a material that is not listed.
  const std::string m2 = error("unlisted.prm",
                               "subsection soil\n  set materials = waste\n  subsection cover\n"
                               "    set density = 1\n  end\nend\n");
  EXPECT_NE(m2.find("cover"), std::string::npos) << m2;
  // A value outside the range of the copied key.
  const std::string m3 = error("range.json",
                               R"({"soil": {"materials": "waste", "waste": {"density": 0}}})");
  EXPECT_NE(m3.find("soil.waste.density"), std::string::npos) << m3;
  // Names: twice, not a word, or a key of the body.
  EXPECT_NE(error("twice.prm", "subsection soil\n  set materials = a, a\nend\n").find("twice"),
            std::string::npos);
  EXPECT_NE(error("word.prm", "subsection soil\n  set materials = A b\nend\n")
                .find("soil.materials"),
            std::string::npos);
  EXPECT_NE(error("clash.prm", "subsection soil\n  set materials = density\nend\n")
                .find("already a key"),
            std::string::npos);
}
