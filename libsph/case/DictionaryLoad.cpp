// Reading a dictionary file: the checks that need the raw text or the whole document, before any reader
// looks at a value.
#include "case/Dictionary.hpp"
#include <fstream>
#include <map>
#include <sstream>

namespace sph {
namespace fs = std::filesystem;

namespace {

// A tab in YAML indentation gives parser messages that do not mention tabs; say so directly.
void rejectTabIndentation(const std::string& file, const std::string& text) {
    std::istringstream in(text);
    std::string line;
    for (int n = 1; std::getline(in, line); ++n) {
        std::size_t i = 0;
        bool tab = false;
        while (i < line.size() && (line[i] == ' ' || line[i] == '\t'))
            tab |= line[i++] == '\t';
        if (tab && i < line.size() && line[i] != '#' && line[i] != '\r')
            throw InputError(file, n, "", "tab character used for indentation; indent with spaces");
    }
}

void rejectDuplicateKeys(const std::string& file, const YAML::Node& node, const std::string& path,
                         int depth) {
    if (depth > 64)
        throw InputError(file, Dictionary::lineOf(node, 0), path, "nesting too deep");
    if (node.IsSequence()) {
        for (std::size_t i = 0; i < node.size(); ++i)
            rejectDuplicateKeys(file, node[i], path + "[" + std::to_string(i) + "]", depth + 1);
    } else if (node.IsMap()) {
        std::map<std::string, int> seen;
        for (auto it = node.begin(); it != node.end(); ++it) {
            const int line = Dictionary::lineOf(it->first, 0);
            if (!it->first.IsScalar())
                throw InputError(file, line, path, "keys must be plain names");
            const std::string key = (path.empty() ? "" : path + ".") + it->first.Scalar();
            auto [pos, fresh] = seen.emplace(it->first.Scalar(), line);
            if (!fresh)
                throw InputError(file, line, key,
                                 "duplicate key (first given on line " + std::to_string(pos->second) + ")");
            rejectDuplicateKeys(file, it->second, key, depth + 1);
        }
    }
}

} // namespace

Dictionary Dictionary::load(const fs::path& path) {
    const std::string file = path.string();
    std::error_code ec;
    std::ifstream in(path, std::ios::binary);
    if (!fs::is_regular_file(path, ec) || !in)
        throw InputError(file, 0, "", "cannot open dictionary");
    std::ostringstream text;
    text << in.rdbuf();
    rejectTabIndentation(file, text.str());
    YAML::Node root;
    try {
        root = YAML::Load(text.str());
    } catch (const YAML::Exception& e) {
        throw InputError(file, e.mark.line >= 0 ? e.mark.line + 1 : 0, "", "invalid YAML: " + e.msg);
    }
    if (root.IsNull())
        root = YAML::Node(YAML::NodeType::Map);
    if (!root.IsMap())
        throw InputError(file, lineOf(root, 0), "", "expected 'key: value' entries");
    rejectDuplicateKeys(file, root, "", 0);
    return Dictionary(file, root, 0, "");
}

} // namespace sph
