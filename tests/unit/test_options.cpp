// option_error_text: Boost's messages for bad options, also when a value
// holds one of Boost's placeholders (on which Boost's what() never returns).
#include <catch2/catch.hpp>

#include <boost/program_options.hpp>
#include <string>

#include "options.hpp"

namespace po = boost::program_options;

TEST_CASE("options: a message without placeholders in its values is Boost's own", "[options]") {
    po::unknown_option plain("--colour");
    const std::string boost_text = po::unknown_option("--colour").what();
    CHECK(vt::option_error_text(plain) == boost_text);
    CHECK(boost_text == "unrecognised option '--colour'");
}

TEST_CASE("options: a value holding a placeholder comes out as it went in", "[options]") {
    po::unknown_option unknown("--x%canonical_option%y%option%");
    CHECK(vt::option_error_text(unknown) == "unrecognised option '--x%canonical_option%y%option%'");
    po::invalid_config_file_syntax line("n%invalid_line%", po::invalid_syntax::unrecognized_line);
    CHECK(vt::option_error_text(line) == "the options configuration file contains an invalid line 'n%invalid_line%'");
    po::invalid_option_value value("%value%");
    value.set_option_name("duration");
    CHECK(vt::option_error_text(value) == "the argument ('%value%') for option 'duration' is invalid");
}

TEST_CASE("options: a value holding every byte still gives a finished message", "[options]") {
    std::string every;
    for (int c = 1; c < 256; ++c) every += static_cast<char>(c);
    po::unknown_option unknown("--x%canonical_option%" + every);
    const std::string text = vt::option_error_text(unknown);
    // No byte is left to stand in for '%': each '%' of the value shows as '?'.
    CHECK(text.rfind("unrecognised option '--x?canonical_option?", 0) == 0);
}
