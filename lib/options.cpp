#include "options.hpp"

#include <algorithm>
#include <iostream>
#include <map>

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

namespace {

// The values a message's placeholders stand for (protected in Boost: named
// through a class derived from the one that declares them).
struct Substitutions : po::error_with_option_name {
    static std::map<std::string, std::string>& of(po::error_with_option_name& e) {
        return e.*(&Substitutions::m_substitutions);
    }
};

}  // namespace

// what() fills the template by replacing each "%name%" with its value until
// none is left, so a value that holds "%name%" itself is replaced for ever.
// Each '%' of the values becomes a byte that neither they nor the template
// hold, and that byte '%' again in the text. In place, not on a copy: a copy
// of the base would lose the message of a derived error (ambiguous_option).
std::string option_error_text(po::error& e) {
    auto* named = dynamic_cast<po::error_with_option_name*>(&e);
    if (!named) return e.what();  // no placeholders
    auto& values = Substitutions::of(*named);
    std::string used;
    for (const auto& kv : values) used += kv.second;
    if (used.find('%') == std::string::npos) return e.what();
    used += named->m_error_template;
    char stand_in = 0;
    for (int c = 1; c < 256 && !stand_in; ++c)
        if (c != '%' && used.find(static_cast<char>(c)) == std::string::npos) stand_in = static_cast<char>(c);
    // Every other byte in use: '%' stays '?', and the text is still finite.
    const char mark = stand_in ? stand_in : '?';
    for (auto& kv : values) std::replace(kv.second.begin(), kv.second.end(), '%', mark);
    std::string text = e.what();
    if (stand_in) std::replace(text.begin(), text.end(), stand_in, '%');
    return text;
}

}  // namespace vt
