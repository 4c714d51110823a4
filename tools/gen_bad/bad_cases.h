// The malformed-input cases of tests/bad/ and the valid controls they are mutated from.
#pragma once

#include <string>
#include <vector>

namespace proxycook::genbad {

struct OutputFile {
    std::string path;  // relative to the output folder, '/' separated
    std::string bytes;
};

struct BadCase {
    std::string file;                 // the input given to `proxycook cook`, relative to the output folder
    int exit_code = 3;                // expected exit code (CONTRACTS.md)
    std::vector<std::string> expect;  // substrings the error message must contain besides the file's path
    std::vector<std::string> args;    // extra arguments after `cook FILE -o OUT.json`; "{tests/bad}" is the folder
    std::string description;          // what is wrong, for people
    std::vector<OutputFile> files;    // the case file first, then companions (an external .bin)
};

// Valid inputs that must cook (exit 0): proof that each case fails for the one thing it changes.
std::vector<BadCase> makeControls();
std::vector<BadCase> makeBadCases();

}  // namespace proxycook::genbad
