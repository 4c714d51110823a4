// Golden files: each case of testdata/golden/cases.txt is cooked and compared byte for byte with its golden file.
// After an intended change of output, run tools/regen-golden and review the diff.
#include <gtest/gtest.h>

#include <cctype>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "support/test_env.h"

namespace proxycook::test {
namespace {

namespace fs = std::filesystem;

struct GoldenCase {
    std::string input;
    std::string golden;
    std::vector<std::string> options;
};

std::vector<GoldenCase> readCases() {
    std::vector<GoldenCase> cases;
    std::ifstream in(testdataDir() / "golden/cases.txt");
    std::string line;
    while (std::getline(in, line)) {
        if (line.empty() || line[0] == '#') continue;
        std::istringstream words(line);
        GoldenCase c;
        words >> c.input >> c.golden;
        for (std::string w; words >> w;)
            c.options.push_back(w);
        if (!c.golden.empty()) cases.push_back(c);
    }
    return cases;
}

// One test per case, so that a failing case does not hide the others. The list is read when the test binary
// starts; a missing or short list fails CasesAreListed below (and then no case runs).
class GoldenCook : public ::testing::TestWithParam<GoldenCase> {};

TEST(Golden, CasesAreListed) {
    EXPECT_GE(readCases().size(), 5u) << "testdata/golden/cases.txt is missing or has fewer than 5 cases";
}

TEST_P(GoldenCook, OutputMatchesItsGoldenFileByteForByte) {
    const GoldenCase& c = GetParam();
    const fs::path dir = makeTempDir("golden");
    const fs::path out = dir / c.golden;
    std::vector<std::string> args{"cook", (testdataDir() / c.input).string(), "-o", out.string(), "-q"};
    args.insert(args.end(), c.options.begin(), c.options.end());
    ProcessResult r = runProxycook(args);
    ASSERT_EQ(r.exit_code, 0) << c.golden << "\n" << r.err;
    const fs::path golden = testdataDir() / "golden" / c.golden;
    ASSERT_TRUE(fs::exists(golden)) << golden << " is missing: run tools/regen-golden";
    EXPECT_TRUE(readFile(out) == readFile(golden))
        << c.golden << " differs from its golden file; if the change is intended, run tools/regen-golden and "
        << "review `git diff testdata/golden` (new output: " << out << ")";
}

// The golden file's name, with every character that is not a letter or digit made '_' (gtest's rule for names).
std::string caseName(const ::testing::TestParamInfo<GoldenCase>& info) {
    std::string name = info.param.golden;
    for (char& ch : name)
        if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
    return name;
}

INSTANTIATE_TEST_SUITE_P(Cases, GoldenCook, ::testing::ValuesIn(readCases()), caseName);
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(GoldenCook);

}  // namespace
}  // namespace proxycook::test
