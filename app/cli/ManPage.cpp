// semshade manpage: the man page, semshade(1), written from the CLI's own option tree, so every
// subcommand, flag, type and default it documents is the one the parser accepts. The build
// runs it into share/man/man1/semshade.1; `cmake --install` installs that file.
#include "Commands.hpp"

#include <cstdio>
#include <string>

namespace semshade::cli {
namespace {

// roff: a backslash is an escape, '-' a hyphen (options want a minus), and a line that starts
// with '.' or '\'' is a request.
std::string roff(const std::string& text) {
    std::string out;
    for (const char c : text) {
        if (c == '\\')
            out += "\\e";
        else if (c == '-')
            out += "\\-";
        else
            out += c;
    }
    if (!out.empty() && (out[0] == '.' || out[0] == '\'')) out.insert(0, "\\&");
    return out;
}

void writeOptions(const CLI::App& cmd) {
    for (const CLI::Option* o : cmd.get_options()) {
        if (o->get_group().empty() || o->get_name() == "--help") continue; // hidden, or the same everywhere
        std::string names;
        for (const auto& n : o->get_snames())
            names += (names.empty() ? "" : ", ") + ("-" + n);
        for (const auto& n : o->get_lnames())
            names += (names.empty() ? "" : ", ") + ("--" + n);
        if (names.empty()) names = o->get_name(); // a positional argument
        std::string type = o->get_type_name();
        std::printf(".TP\n\\fB%s\\fR%s\n", roff(names).c_str(),
                    o->get_type_size() == 0 || type.empty() ? "" : (" \\fI" + roff(type) + "\\fR").c_str());
        std::string text = o->get_description();
        if (!o->get_default_str().empty()) text += " (default: " + o->get_default_str() + ")";
        if (o->get_required()) text += " (required)";
        std::printf("%s\n", roff(text).c_str());
    }
}

void writeCommand(const CLI::App& cmd, const std::string& path) {
    if (cmd.get_group().empty()) return; // hidden (this command among them)
    std::printf(".SS \"%s\"\n%s\n", roff(path).c_str(), roff(cmd.get_description()).c_str());
    writeOptions(cmd);
    for (const CLI::App* sub : cmd.get_subcommands({}))
        writeCommand(*sub, path + " " + sub->get_name());
}

} // namespace

Action addManPageCommand(CLI::App& app) {
    CLI::App* cmd =
        app.add_subcommand("manpage", "Print the semshade(1) man page (roff) generated from this help");
    cmd->group(""); // hidden: the build runs it
    return [&app] {
        std::printf(".TH SEMSHADE 1 \"\" \"%s\" \"User Commands\"\n", roff(app.version()).c_str());
        std::printf(".SH NAME\nsemshade \\- %s\n", roff(app.get_description().substr(10)).c_str());
        std::printf(".SH SYNOPSIS\n\\fBsemshade\\fR \\fICOMMAND\\fR [\\fIOPTIONS\\fR]\n");
        std::printf(
            ".SH DESCRIPTION\nEvery command and subcommand prints its own help with \\fB\\-\\-help\\fR. "
            "Usage errors exit with status 2, run-time errors with 1; each error is one line on stderr.\n");
        std::printf(".SH COMMANDS\n");
        for (const CLI::App* sub : app.get_subcommands({}))
            writeCommand(*sub, "semshade " + sub->get_name());
        std::printf(
            ".SH FILES\n.TP\n\\fIPREFIX/share/semshade/presets\\fR\nShipped presets (read-only).\n"
            ".TP\n\\fI$XDG_DATA_HOME/semshade/presets\\fR (default \\fI~/.local/share/semshade/presets\\fR)\n"
            "User presets; found before shipped presets of the same name.\n"
            ".SH SEE ALSO\n\\fBsemshade\\-studio\\fR(1) (\\fBsemshade\\-studio \\-\\-help\\fR)\n");
        return 0;
    };
}

} // namespace semshade::cli
