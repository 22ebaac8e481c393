#include "options.hpp"

#include <iostream>

namespace po = boost::program_options;

namespace vt {

bool parse_options(int argc, char** argv, const po::options_description& visible,
                   const po::options_description& hidden, Positional positional, po::variables_map& vm,
                   const char* help_note) {
    po::options_description all;
    all.add(visible).add(hidden);
    po::positional_options_description pos;
    if (positional.name) pos.add(positional.name, positional.max_count);
    po::store(po::command_line_parser(argc, argv).options(all).positional(pos).run(), vm);
    if (vm.count("help")) {
        std::cout << visible << "\n" << help_note;
        return false;
    }
    po::notify(vm);
    return true;
}

}  // namespace vt
