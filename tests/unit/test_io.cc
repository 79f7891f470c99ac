#include <softgrain/base/exceptions.h>
#include <softgrain/base/parameter_helpers.h>
#include <softgrain/io/csv_table.h>
#include <softgrain/io/json_summary.h>

#include <gtest/gtest.h>

#include <cmath>

using namespace softgrain;

TEST(CsvTable, HeaderAndRows)
{
  CsvTable t({"a", "b", "c"});
  t.new_row();
  t.set("a", 1.5);
  t.set("c", 2.0);
  t.new_row();
  t.set("b", std::string("x"));
  EXPECT_EQ(t.to_string(), "a,b,c\n1.5,,2\n,x,\n");
  EXPECT_THROW(t.set("a", std::nan("")), SolverFailure);
  EXPECT_THROW(t.set("d", 1.0), std::logic_error);
}

TEST(JsonSummary, OrderedKeysAndNoNaN)
{
  JsonSummary s;
  s.set("b", 2.5);
  s.set("a", "x\"y");
  s.set("n", 3);
  s.set("b", 1.0);
  EXPECT_EQ(s.to_string(), "{\n  \"b\": 1,\n  \"a\": \"x\\\"y\",\n  \"n\": 3\n}\n");
  EXPECT_THROW(s.set("z", std::nan("")), SolverFailure);
}

TEST(ParameterHelpers, ListsAreCheckedAndNamed)
{
  EXPECT_EQ(parse_unsigned_list("1, 2,4", "X", 1, 4),
            (std::vector<unsigned int>{1, 2, 4}));
  try
    {
      parse_unsigned_list("1,5", "Refinement study/Degrees", 1, 4);
      FAIL();
    }
  catch (const InputError &e)
    {
      EXPECT_NE(std::string(e.what()).find("Refinement study/Degrees"),
                std::string::npos);
    }
  EXPECT_THROW(parse_unsigned_list("", "X", 0, 3), InputError);
  EXPECT_THROW(parse_double_list("1e-4, abc", "X", 0, 1), InputError);
  EXPECT_EQ(parse_double_list("1e-4,0.5", "X", 0, 1).size(), 2u);
}
