#include "kumite/command_line.h"

#include <algorithm>

namespace po = boost::program_options;

namespace kumite {

po::variables_map parseArgs(const std::vector<std::string>& args, const po::options_description& options,
                            const po::positional_options_description* positional) {
  po::variables_map vm;
  try {
    // Parsed without the positional names first: Boost then leaves every word no option took
    // nameless (and store() would drop it silently), so the strays can be named here.
    po::parsed_options parsed = po::command_line_parser(args).options(options).run();
    const unsigned allowed = positional ? positional->max_total_count() : 0;
    unsigned position = 0;
    std::vector<std::string> stray;
    for (auto& option : parsed.options) {
      if (option.position_key < 0) continue;
      if (position < allowed)
        option.string_key = positional->name_for_position(position);
      else
        stray.insert(stray.end(), option.original_tokens.begin(), option.original_tokens.end());
      ++position;
    }
    if (!stray.empty()) {
      std::string names;
      for (const auto& w : stray) names += (names.empty() ? "'" : ", '") + w + "'";
      throw UsageError((stray.size() == 1 ? "unexpected argument " : "unexpected arguments ") + names);
    }
    po::store(parsed, vm);
    po::notify(vm);
  } catch (const po::error& e) {
    throw UsageError(e.what());
  }
  return vm;
}

std::string nearestWord(const std::string& word, const std::vector<std::string>& candidates) {
  // Optimal string alignment distance: Levenshtein plus swaps of neighbouring letters.
  const auto distance = [](const std::string& a, const std::string& b) {
    std::vector<std::vector<std::size_t>> d(a.size() + 1, std::vector<std::size_t>(b.size() + 1));
    for (std::size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
    for (std::size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i)
      for (std::size_t j = 1; j <= b.size(); ++j) {
        const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
        d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
        if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
      }
    return d[a.size()][b.size()];
  };
  const std::size_t limit = word.size() >= 5 ? 2 : 1;
  std::string best;
  std::size_t best_distance = limit + 1;
  for (const auto& c : candidates) {
    const std::size_t dist = distance(word, c);
    if (dist < best_distance) {
      best = c;
      best_distance = dist;
    }
  }
  return best;
}

void addDataOption(po::options_description& options) {
  options.add_options()("data", po::value<std::string>()->value_name("DIR"),
                        "data folder holding character.kv and params.kv (default: the built-in data/)");
}

Model loadModelFrom(const po::variables_map& vm) {
  return loadModel(vm.count("data") ? std::filesystem::path(vm["data"].as<std::string>()) : defaultDataDir());
}

}  // namespace kumite
