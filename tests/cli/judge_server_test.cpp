// tools/judge-server.mjs must answer exactly what the validators it serves print and exit with when run as commands:
// each served script runs on a handful of inputs (valid and broken documents, a schema ajv rejects, missing files,
// usage errors, relative paths, a schema changed on disk between two calls at the same path) both as a spawned node
// process and through a server this test starts on its own socket, and the two {status, out, err} must be identical.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "cli/cli_test_helpers.h"
#include "support/test_env.h"

namespace proxycook::test {
namespace {

namespace fs = std::filesystem;

std::string tool(const std::string& name) { return (sourceDir() / "tools" / name).string(); }

// The current directory for one scope (relative-path cases), restored on exit.
struct InDirectory {
    fs::path saved = fs::current_path();
    explicit InDirectory(const fs::path& dir) { fs::current_path(dir); }
    ~InDirectory() { fs::current_path(saved); }
    InDirectory(const InDirectory&) = delete;
    InDirectory& operator=(const InDirectory&) = delete;
};

class JudgeServer : public ::testing::Test {
protected:
    static inline pid_t pid_ = -1;
    static inline fs::path socket_;

    static void SetUpTestSuite() {
        if (!haveNodeTools()) return;
        // A short path: sun_path holds 108 bytes and the build tree may be deep.
        socket_ = fs::temp_directory_path() / ("proxycook-judge-test-" + std::to_string(::getpid()) + ".sock");
        const std::string script = tool("judge-server.mjs"), socket = socket_.string();
        pid_ = fork();
        if (pid_ == 0) {
            execlp("node", "node", script.c_str(), socket.c_str(), static_cast<char*>(nullptr));
            _exit(127);
        }
        // Ready when it answers (a usage error of validate-json, which needs no file); up to 30 s on a busy machine.
        for (int i = 0; i < 300; ++i) {
            if (askJudgeServer(socket_, {"node", tool("validate-json.mjs")})) return;
            int status = 0;
            if (pid_ > 0 && waitpid(pid_, &status, WNOHANG) == pid_) break;  // it died
            std::this_thread::sleep_for(std::chrono::milliseconds(100));
        }
        ADD_FAILURE() << "tools/judge-server.mjs did not answer on " << socket_;
    }

    static void TearDownTestSuite() {
        if (pid_ > 0) {
            ::kill(pid_, SIGTERM);
            int status = 0;
            waitpid(pid_, &status, 0);
            EXPECT_FALSE(fs::exists(socket_)) << "the server left its socket behind";
        }
        pid_ = -1;
    }

    void SetUp() override {
        if (!haveNodeTools())
            GTEST_SKIP() << "node or node_modules missing (run tools/setup); skipping judge server test";
        ASSERT_GT(pid_, 0);
    }

    // Runs argv spawned and served; both must agree byte for byte, and the exit code must be `expected` (so each
    // case really reaches the branch it is meant to test). Returns the spawned result.
    static ProcessResult expectSame(const std::vector<std::string>& argv, int expected, const std::string& label) {
        const ProcessResult spawned = spawnProcess(argv);
        const std::optional<ProcessResult> served = askJudgeServer(socket_, argv);
        EXPECT_EQ(spawned.exit_code, expected) << label << "\n" << spawned.out << spawned.err;
        if (!served) {
            ADD_FAILURE() << label << ": not served";
            return spawned;
        }
        EXPECT_EQ(served->exit_code, spawned.exit_code) << label;
        EXPECT_EQ(served->out, spawned.out) << label;
        EXPECT_EQ(served->err, spawned.err) << label;
        return spawned;
    }
};

TEST_F(JudgeServer, GltfValidatorAnswersAsTheCommand) {
    const std::string script = tool("validate-gltf.mjs");
    const fs::path dir = makeTempDir("judge-gltf");
    writeFile(dir / "broken.gltf", R"({
  "asset": {"version": "2.0"},
  "buffers": [{"uri": "missing.bin", "byteLength": 36}],
  "bufferViews": [{"buffer": 0, "byteLength": 36}],
  "accessors": [{"bufferView": 0, "componentType": 5126, "count": 30, "type": "VEC3"}],
  "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}]
})");
    writeFile(dir / "garbage.glb", "not a glb at all");
    expectSame({"node", script, (testdataDir() / "boxman.gltf").string()}, 0, "boxman.gltf");
    expectSame({"node", script, (testdataDir() / "boxman.glb").string()}, 0, "boxman.glb");
    expectSame({"node", script, (testdataDir() / "layouts.gltf").string()}, 0, "layouts.gltf");
    const ProcessResult broken = expectSame({"node", script, (dir / "broken.gltf").string()}, 1, "broken.gltf");
    EXPECT_NE(broken.out.find("\"numErrors\""), std::string::npos) << broken.out;
    expectSame({"node", script, (dir / "garbage.glb").string()}, 1, "garbage.glb");
    expectSame({"node", script, (dir / "missing.gltf").string()}, 2, "missing file");
    expectSame({"node", script}, 2, "no arguments");
    expectSame({"node", script, "-x"}, 2, "an option");
    expectSame({"node", script, "a.gltf", "b.gltf"}, 2, "two files");
    {
        InDirectory here(testdataDir());
        const ProcessResult relative = expectSame({"node", script, "boxman.gltf"}, 0, "relative path");
        EXPECT_NE(relative.out.find("\"file\": \"boxman.gltf\""), std::string::npos) << relative.out;
    }
    {
        // Relative to the caller's directory, not the server's: the same name in another folder is another file.
        InDirectory here(dir);
        expectSame({"node", script, "broken.gltf"}, 1, "relative path elsewhere");
        expectSame({"node", script, "boxman.gltf"}, 2, "relative path that does not exist here");
    }
    expectSame({"node", script, (testdataDir() / "boxman.glb").string()}, 0, "boxman.glb after the others");
}

TEST_F(JudgeServer, JsonValidatorAnswersAsTheCommand) {
    const std::string script = tool("validate-json.mjs");
    const std::string proxy_schema = (sourceDir() / "schemas" / "collision-proxy.schema.json").string();
    const fs::path dir = makeTempDir("judge-json");
    const fs::path proxy = dir / "proxy.json";
    const ProcessResult cook =
        runProxycook({"cook", (testdataDir() / "boxman.glb").string(), "-o", proxy.string(), "-q"});
    ASSERT_EQ(cook.exit_code, 0) << cook.err;
    writeFile(dir / "empty.json", "{}");
    writeFile(dir / "malformed.json", "{ not json");
    expectSame({"node", script, proxy_schema, proxy.string()}, 0, "cooked proxy");
    expectSame({"node", script, proxy_schema, (dir / "empty.json").string()}, 1, "empty object");
    expectSame({"node", script, proxy_schema, proxy.string(), (dir / "empty.json").string(), proxy.string()}, 1,
               "valid, invalid, valid");
    expectSame({"node", script, proxy_schema, (dir / "malformed.json").string()}, 2, "malformed document");
    expectSame({"node", script, proxy_schema, proxy.string(), (dir / "missing.json").string()}, 2, "missing document");
    expectSame({"node", script}, 2, "no arguments");
    expectSame({"node", script, proxy_schema}, 2, "no document");
    expectSame({"node", script, "--help"}, 0, "--help");
    expectSame({"node", script, proxy_schema, proxy.string(), "--bogus"}, 2, "unknown option");
    expectSame({"node", script, proxy_schema, proxy.string(), "--ref"}, 2, "--ref without a file");

    // A schema rewritten at the same path between two calls: the second call judges the new text.
    const std::string schema = (dir / "schema.json").string();
    writeFile(dir / "doc.json", R"({"a": 1})");
    writeFile(schema, R"({"$schema": "https://json-schema.org/draft/2020-12/schema", "type": "object",
                         "properties": {"a": {"type": "integer"}}, "required": ["a"]})");
    expectSame({"node", script, schema, (dir / "doc.json").string()}, 0, "schema v1");
    writeFile(schema, R"({"$schema": "https://json-schema.org/draft/2020-12/schema", "type": "object",
                         "properties": {"a": {"type": "integer"}, "b": {"type": "string"}}, "required": ["a", "b"]})");
    expectSame({"node", script, schema, (dir / "doc.json").string()}, 1, "schema v2 at the same path");
    writeFile(schema, R"({"type": "object", "propertiez": {}})");  // strict mode: an unknown keyword
    expectSame({"node", script, schema, (dir / "doc.json").string()}, 2, "schema ajv rejects");
    writeFile(schema, "{ not json");
    expectSame({"node", script, schema, (dir / "doc.json").string()}, 2, "schema that is not JSON");

    // --ref: a schema referring to another by $id, with and without it.
    writeFile(dir / "main.schema.json", R"({"$schema": "https://json-schema.org/draft/2020-12/schema",
        "$id": "https://example.com/main.schema.json", "$ref": "https://example.com/other.schema.json"})");
    writeFile(dir / "other.schema.json", R"({"$schema": "https://json-schema.org/draft/2020-12/schema",
        "$id": "https://example.com/other.schema.json", "type": "object",
        "properties": {"a": {"type": "integer"}}, "required": ["a"]})");
    const std::string main_schema = (dir / "main.schema.json").string(), other = (dir / "other.schema.json").string();
    expectSame({"node", script, main_schema, (dir / "doc.json").string(), "--ref", other}, 0, "with --ref");
    expectSame({"node", script, main_schema, (dir / "empty.json").string(), "--ref", other}, 1, "with --ref, invalid");
    expectSame({"node", script, main_schema, (dir / "doc.json").string()}, 2, "without the --ref it needs");
    expectSame({"node", script, main_schema, (dir / "doc.json").string(), "--ref", (dir / "gone.json").string()}, 2,
               "a --ref that does not exist");
    {
        InDirectory here(dir);
        expectSame({"node", script, "main.schema.json", "doc.json", "empty.json", "--ref", "other.schema.json"}, 1,
                   "relative paths");
    }
    expectSame({"node", script, proxy_schema, proxy.string()}, 0, "cooked proxy after the others");
}

TEST_F(JudgeServer, PhysicsValidatorAnswersAsTheCommand) {
    PROXYCOOK_REQUIRE_SPECS();
    const std::string script = tool("validate-physics.mjs");
    const std::string specs = specsDir().string();
    const fs::path dir = makeTempDir("judge-physics");
    const fs::path cooked = dir / "boxman.glb";
    const ProcessResult cook = runProxycook(
        {"cook", (testdataDir() / "boxman.glb").string(), "-o", cooked.string(), "-q", "--gltf-physics", "both"});
    ASSERT_EQ(cook.exit_code, 0) << cook.err;
    // An out-of-range shape index, a negative OMI mass, a required physics extension and an empty list.
    writeFile(dir / "bad.gltf", R"({
  "asset": {"version": "2.0"},
  "extensionsUsed": ["KHR_physics_rigid_bodies", "KHR_implicit_shapes", "OMI_physics_body"],
  "extensionsRequired": ["KHR_physics_rigid_bodies"],
  "extensions": {"KHR_implicit_shapes": {"shapes": [{"type": "sphere", "sphere": {"radius": 1}}]}},
  "nodes": [{"extensions": {"KHR_physics_rigid_bodies": {"collider": {"geometry": {"shape": 5}}},
                            "OMI_physics_body": {"motion": {"type": "dynamic", "mass": -1}}}}],
  "meshes": []
})");
    writeFile(dir / "null.gltf", "null");
    writeFile(dir / "text.gltf", "not json");
    const ProcessResult good = expectSame({"node", script, cooked.string(), "--specs", specs}, 0, "cooked glb");
    EXPECT_EQ(good.out.find("\"numChecked\": 0"), std::string::npos) << "nothing checked:\n" << good.out;
    expectSame({"node", script, (testdataDir() / "boxman.glb").string(), "--specs", specs}, 0, "no physics");
    expectSame({"node", script, (dir / "bad.gltf").string(), "--specs", specs}, 1, "broken physics");
    expectSame({"node", script, (dir / "text.gltf").string(), "--specs", specs}, 2, "not a glTF");
    expectSame({"node", script, (dir / "missing.glb").string(), "--specs", specs}, 2, "missing file");
    expectSame({"node", script, cooked.string(), "--specs", (dir / "no-specs").string()}, 2, "missing specs");
    expectSame({"node", script}, 2, "no arguments");
    expectSame({"node", script, cooked.string(), "--specs"}, 2, "--specs without a folder");
    expectSame({"node", script, cooked.string(), "-v"}, 2, "unknown option");
    {
        InDirectory here(dir);
        expectSame({"node", script, "boxman.glb", "--specs", specs}, 0, "relative file");
        expectSame({"node", script, "bad.gltf", "--specs", fs::relative(specs, dir).string()}, 1, "relative specs");
    }

    // A copy of the specs, judged, then one schema broken in place: the second call must see the broken text.
    const fs::path copy = dir / "specs";
    fs::create_directories(copy);
    fs::copy(specsDir() / "gltf-core-schema", copy / "gltf-core-schema", fs::copy_options::recursive);
    fs::copy(specsDir() / "gltf-physics", copy / "gltf-physics", fs::copy_options::recursive);
    expectSame({"node", script, cooked.string(), "--specs", copy.string()}, 0, "copied specs");
    writeFile(copy / "gltf-physics" / "schema" / "node.KHR_physics_rigid_bodies.schema.json", "{ not json");
    expectSame({"node", script, cooked.string(), "--specs", copy.string()}, 2, "a schema broken in place");

    // A judge that throws (a document that is JSON null) is not served: the client runs the command, which dies
    // with exit 1. The server answers the next request as before.
    const std::vector<std::string> crash{"node", script, (dir / "null.gltf").string(), "--specs", specs};
    EXPECT_FALSE(askJudgeServer(socket_, crash).has_value());
    EXPECT_EQ(spawnProcess(crash).exit_code, 1);
    expectSame({"node", script, cooked.string(), "--specs", specs}, 0, "after a crash");
}

TEST_F(JudgeServer, ServesOnlyItsOwnValidators) {
    // Not a served script, or a served name outside this checkout's tools/: no answer, the caller spawns node.
    EXPECT_FALSE(askJudgeServer(socket_, {"node", tool("jolt-check.mjs"), "x.glb"}).has_value());
    EXPECT_FALSE(askJudgeServer(socket_, {"node", (testdataDir() / "validate-json.mjs").string()}).has_value());
    EXPECT_FALSE(askJudgeServer(socket_, {"python3", tool("validate-json.mjs")}).has_value());
    // No server at all: nothing, quickly.
    EXPECT_FALSE(
        askJudgeServer(makeTempDir("judge-none") / "none.sock", {"node", tool("validate-json.mjs")}).has_value());
}

}  // namespace
}  // namespace proxycook::test
