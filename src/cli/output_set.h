// cli: planning and committing the set of files one cook writes (main output, side buffers, report, depfile).
//
// Planning: before anything is written, every output is checked against every input (the file and each buffer it
// read, the config) and against the other outputs (same file = same canonical path, or the same device and inode),
// and an existing output must be one proxycook wrote: a main .json / .gltf / .glb whose generator names
// proxycook, a side buffer that the existing proxycook main output beside it references, an HTML report whose
// generator meta names proxycook, a depfile in Makefile syntax (text whose first line is "TARGET:"). Anything else
// is refused (Usage, exit 1) with a message naming the file and why.
//
// Committing: every file is written to a temporary ".NAME.tmp-XXXXXX" beside it first (a full disk or a size limit
// fails here, and every temporary file is removed: the old set stays whole); then, with INT/TERM/HUP blocked and
// each output folder locked (flock) against other proxycook runs, the temporary files are renamed in the given
// order (the caller puts the main file last, so a reader never sees a main file without its buffers). Concurrent
// cooks of one target therefore leave one run's complete set. installTempFileCleanup makes INT, TERM and HUP remove
// the temporary files of a run that is interrupted before it commits; XFSZ is ignored, so exceeding a file-size limit
// fails the write (exit 2) and the temporary files are removed as on any failure. INT/TERM/HUP arriving while any
// thread creates a temporary file or renames a set are held until that ends (then the process dies of them).
#pragma once

#include <string>
#include <vector>

#include "common/result.h"

namespace proxycook::cli {

enum class OutputRole { Main, Side, Report, Depfile };

struct PlannedOutput {
    std::string path;
    OutputRole role = OutputRole::Main;
    std::string main_path;  // for a side file: the main output that references it
};

// The checks above. `inputs`: every file the cook reads (inputs, their buffers, the config).
Status checkOutputPlan(const std::vector<PlannedOutput>& outputs, const std::vector<std::string>& inputs);

struct OutputFile {
    std::string path;
    std::string bytes;
};

// Writes the set as described above. Errors: Io (a temporary file cannot be created, written or flushed, a
// rename fails); nothing is renamed unless every temporary file was written.
Status commitOutputSet(const std::vector<OutputFile>& files);

// Installs the INT/TERM/HUP handlers (remove registered temporary files, then die of the signal) and ignores XFSZ.
void installTempFileCleanup();

// The side files (gltfSideFiles) that the existing proxycook output `main` references and `new_files` does not
// write: removed after the new set is committed, so no stale buffer of an earlier cook is left behind.
std::vector<std::string> staleSideFiles(const std::string& main, const std::vector<OutputFile>& new_files);

// The side files a .gltf output may write beside it (STEM.physics.bin, STEM.bin); none for other outputs.
std::vector<std::string> gltfSideFiles(const std::string& output);

}  // namespace proxycook::cli
