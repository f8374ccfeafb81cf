// SPDX-License-Identifier: GPL-3.0-or-later
#include "app/cli/command.h"
#include "app/version.h"
#include "ml/base/runtime.h"

#include <iostream>
#include <string>
#include <vector>

int main(int argc, char** argv)
{
    std::vector<std::string> args(argv + 1, argv + argc);
    hp::ml::configureRuntime();
    if (!args.empty() && args[0] == "--version") {
        const hp::ml::RuntimeInfo info = hp::ml::runtimeInfo();
        std::cout << "handprobe " << hp::app::kVersion << "\n"
                  << hp::ml::describeRuntime(info) << "\n"
                  << hp::ml::runtimeWarnings(info);
        return 0;
    }
    if (args.empty())
        args.push_back("gui");
    return hp::app::runCommandLine(args, std::cout, std::cerr);
}
