// Golden files: each case of testdata/golden/cases.txt is cooked and compared byte for byte with its golden file.
// After an intended change of output, run tools/regen-golden and review the diff.
#include <gtest/gtest.h>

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
        for (std::string w; words >> w;) c.options.push_back(w);
        if (!c.golden.empty()) cases.push_back(c);
    }
    return cases;
}

TEST(Golden, CookOutputsMatchTheirGoldenFilesByteForByte) {
    const std::vector<GoldenCase> cases = readCases();
    ASSERT_GE(cases.size(), 5u) << "testdata/golden/cases.txt is missing or empty";
    const fs::path dir = makeTempDir("golden");
    for (const GoldenCase& c : cases) {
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
}

}  // namespace
}  // namespace proxycook::test
