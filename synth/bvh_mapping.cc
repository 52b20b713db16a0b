#include "synth/bvh_mapping.h"

#include <algorithm>
#include <cctype>
#include <initializer_list>
#include <iterator>

#include "tracker/model/error.h"

namespace qmocap::synth {
namespace {

bool Contains(std::string_view s, std::string_view word) {
  return s.find(word) != std::string_view::npos;
}

bool ContainsAny(std::string_view s,
                 std::initializer_list<std::string_view> words) {
  return std::any_of(words.begin(), words.end(),
                     [&](std::string_view w) { return Contains(s, w); });
}

// Lower-case letters and digits of the name, namespace dropped:
// "Bip01 L Forearm" -> "bip01lforearm".
std::string Compact(std::string_view name) {
  std::string out;
  for (const char c : StripNamespace(name)) {
    if (std::isalnum(static_cast<unsigned char>(c))) {
      out += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    }
  }
  return out;
}

// Words a single side letter is glued to: "lShldr", "rradius", "lhand",
// and OptiTrack's "LUArm", "LFArm" (compact: "luarm", "lfarm").
bool StartsWithBodyWord(std::string_view w) {
  for (const std::string_view body :
       {"shoulder", "shldr",    "collar",  "clav",    "scapula",  "arm",
        "uparm",    "upperarm", "humerus", "forearm", "lowerarm", "loarm",
        "uarm",     "farm",     "elbow",   "radius",  "ulna",     "wrist",
        "hand",     "finger",   "thumb",   "index",   "pinky",    "femur",
        "tibia",    "thigh",    "shin",    "knee",    "leg",      "upleg",
        "foot",     "toe",      "hip",     "ankle",   "heel"}) {
    if (w.substr(0, body.size()) == body) return true;
  }
  return false;
}

// OptiTrack Motive's forearm: "LFArm", "RFArm" ("lfarm", "rfarm").
bool IsOptiTrackForearm(const std::string& compact) {
  return compact == "lfarm" || compact == "rfarm";
}

// A compact name without its digits: the segments of one bone split in two
// ("upperarm01.L", "upperarm02.L") have the same.
std::string WithoutDigits(const std::string& name) {
  std::string out;
  for (const char c : name) {
    if (std::isdigit(static_cast<unsigned char>(c)) == 0) out += c;
  }
  return out;
}

// 0: named elbow, 1: forearm or lower arm, 2: radius or ulna (the ASF bone
// that starts at the elbow); -1: none. A lower rank wins.
int ElbowRank(const std::string& compact) {
  if (Contains(compact, "elbow")) return 0;
  if (ContainsAny(compact, {"forearm", "lowerarm", "lowarm", "loarm"}) ||
      IsOptiTrackForearm(compact)) {
    return 1;
  }
  if (ContainsAny(compact, {"radius", "ulna"})) return 2;
  return -1;
}

bool IsHandName(const std::string& compact) {
  return ContainsAny(compact, {"wrist", "hand", "palm", "carpal"});
}

bool IsClavicleName(const std::string& compact) {
  return ContainsAny(compact, {"clav", "collar", "scapula"});
}

const char* SideWord(Side side) {
  return side == Side::kRight ? "right" : "left";
}

std::string Quoted(const std::string& name) { return "'" + name + "'"; }

std::string JoinNames(const BvhClip& clip, const std::vector<int>& joints) {
  std::string out;
  for (const int j : joints) {
    out += (out.empty() ? "" : ", ") + Quoted(clip.joint_names()[j]);
  }
  return out;
}

[[noreturn]] void Fail(const BvhClip& clip, const std::string& where,
                       const std::string& why) {
  std::string names;
  for (std::size_t j = 0; j < clip.joint_names().size(); ++j) {
    if (clip.IsEndSite(static_cast<int>(j))) continue;
    names += (names.empty() ? "" : ", ") + clip.joint_names()[j];
  }
  throw InputError(
      where, "key 'motion.mapping'",
      "cannot detect the arm joints of " + clip.file() + ": " + why +
          " (joints: " + names +
          "); give them explicitly, e.g. mapping: {right: {shoulder: "
          "RightArm, elbow: RightForeArm, wrist: RightHand}, left: "
          "{shoulder: LeftArm, elbow: LeftForeArm, wrist: LeftHand}, root: "
          "Hips} (docs/retargeting.md)");
}

bool IsAncestorOrSelf(const std::vector<int>& parents, int ancestor, int j) {
  for (; j >= 0; j = parents[j]) {
    if (j == ancestor) return true;
  }
  return false;
}

}  // namespace

std::string_view StripNamespace(std::string_view name) {
  const std::size_t cut = name.find_last_of(":|");
  return cut == std::string_view::npos ? name : name.substr(cut + 1);
}

std::vector<std::string> NameWords(std::string_view name) {
  const std::string_view base = StripNamespace(name);
  auto at = [&](std::size_t i) {
    return i < base.size() ? static_cast<unsigned char>(base[i]) : 0;
  };
  auto lower = [&](std::size_t i) { return std::islower(at(i)) != 0; };
  auto upper = [&](std::size_t i) { return std::isupper(at(i)) != 0; };
  std::vector<std::string> words;
  std::string word;
  for (std::size_t i = 0; i < base.size(); ++i) {
    if (std::isalnum(at(i)) == 0) {
      if (!word.empty()) words.push_back(std::move(word));
      word.clear();
      continue;
    }
    // A new word at "aB" (LeftArm), at "ABc" (LHip) and at "1a" (Finger0Nub).
    const bool boundary =
        !word.empty() &&
        ((lower(i - 1) && upper(i)) ||
         (upper(i - 1) && upper(i) && lower(i + 1)) ||
         (std::isdigit(at(i - 1)) != 0 && std::isalpha(at(i)) != 0));
    if (boundary) {
      words.push_back(std::move(word));
      word.clear();
    }
    word += static_cast<char>(std::tolower(at(i)));
  }
  if (!word.empty()) words.push_back(std::move(word));
  return words;
}

std::optional<Side> SideOfName(std::string_view name) {
  bool left = false, right = false;
  for (const std::string& w : NameWords(name)) {
    if (w == "l" || w.rfind("left", 0) == 0) {
      left = true;
    } else if (w == "r" || w.rfind("right", 0) == 0) {
      right = true;
    } else if (w.size() > 1 && (w[0] == 'l' || w[0] == 'r') &&
               StartsWithBodyWord(std::string_view(w).substr(1))) {
      (w[0] == 'l' ? left : right) = true;
    }
  }
  if (!left && !right) {
    // A side letter glued to an abbreviation that is a word of its own in
    // the name: OptiTrack's "LUArm", "RFArm" ("lu arm", "rf arm").
    const std::string c = Compact(name);
    if (c.size() > 1 && (c[0] == 'l' || c[0] == 'r') &&
        StartsWithBodyWord(std::string_view(c).substr(1))) {
      (c[0] == 'l' ? left : right) = true;
    }
  }
  if (left == right) return std::nullopt;
  return left ? Side::kLeft : Side::kRight;
}

bool IsTwistName(std::string_view name) {
  if (Contains(Compact(name), "twist")) return true;
  for (const std::string& w : NameWords(name)) {
    const std::size_t n = w.size();
    if (w.rfind("roll", 0) == 0 || (n > 4 && w.compare(n - 4, 4, "roll") == 0))
      return true;
  }
  return false;
}

std::array<ArmMapping, 2> DetectArmMapping(const BvhClip& clip,
                                           const std::string& where) {
  const std::vector<std::string>& names = clip.joint_names();
  const std::vector<int>& parents = clip.parents();
  const int n = static_cast<int>(names.size());
  std::vector<std::vector<int>> children(n);
  for (int j = 0; j < n; ++j) {
    if (parents[j] >= 0) children[parents[j]].push_back(j);
  }
  std::vector<Eigen::Vector3d> p;
  clip.RestPositions(&p);
  double size = 0.0;
  for (const Eigen::Vector3d& x : p) size = std::max(size, (x - p[0]).norm());
  // Joints closer than this in the rest pose are one joint centre (a helper
  // with a zero offset).
  const double same = 1e-6 * size;
  auto coincide = [&](int a, int b) { return (p[a] - p[b]).norm() <= same; };

  std::vector<std::string> compact(n);
  std::vector<std::string> stem(n);  // compact without digits
  std::vector<std::optional<Side>> side(n);
  std::vector<bool> twist(n);
  for (int j = 0; j < n; ++j) {
    compact[j] = Compact(names[j]);
    stem[j] = WithoutDigits(compact[j]);
    side[j] = SideOfName(names[j]);
    twist[j] = IsTwistName(names[j]);
  }

  std::array<ArmMapping, 2> mapping;
  std::array<std::array<int, 3>, 2> chain;  // shoulder, elbow, wrist
  for (const Side s : kSides) {
    const std::string arm = SideWord(s);
    // 1. The elbow.
    int best = 3;
    std::vector<int> elbows;
    for (int j = 0; j < n; ++j) {
      const int rank = ElbowRank(compact[j]);
      if (rank < 0 || clip.IsEndSite(j) || twist[j] || side[j] != s) continue;
      if (rank < best) elbows.clear();
      if (rank <= best) elbows.push_back(j);
      best = std::min(best, rank);
    }
    if (elbows.empty()) {
      Fail(clip, where,
           "no " + arm +
               " elbow (a joint named like elbow, forearm, lowerarm or "
               "radius with a " +
               arm + " marker)");
    }
    std::vector<int> top;  // candidates with no candidate above them
    for (const int e : elbows) {
      const bool below = std::any_of(elbows.begin(), elbows.end(), [&](int o) {
        return o != e && IsAncestorOrSelf(parents, o, e);
      });
      if (!below) top.push_back(e);
    }
    if (top.size() != 1) {
      Fail(clip, where,
           "several joints could be the " + arm +
               " elbow: " + JoinNames(clip, top));
    }
    const int elbow = top[0];

    // 2. The shoulder.
    int shoulder = parents[elbow];
    while (shoulder >= 0 && (twist[shoulder] || coincide(shoulder, elbow))) {
      shoulder = parents[shoulder];
    }
    // An upper arm in segments ("upperarm01" -> "upperarm02"): the first.
    while (shoulder >= 0 && parents[shoulder] >= 0 &&
           stem[parents[shoulder]] == stem[shoulder]) {
      shoulder = parents[shoulder];
    }
    if (shoulder < 0) {
      Fail(clip, where,
           "no joint above the " + arm + " elbow " + Quoted(names[elbow]));
    }
    if (IsClavicleName(compact[shoulder])) {
      Fail(clip, where,
           "the joint above the " + arm + " elbow " + Quoted(names[elbow]) +
               " is " + Quoted(names[shoulder]) +
               ", a clavicle: no upper-arm joint between them");
    }

    // 3. The wrist.
    std::vector<int> below;
    std::vector<int> stack(children[elbow].rbegin(), children[elbow].rend());
    while (!stack.empty()) {
      const int j = stack.back();
      stack.pop_back();
      if (clip.IsEndSite(j)) continue;
      // Past twist helpers, joints at the elbow's centre and the forearm's
      // further segments ("lowerarm01" -> "lowerarm02").
      if (twist[j] || coincide(j, elbow) || stem[j] == stem[elbow]) {
        stack.insert(stack.end(), children[j].rbegin(), children[j].rend());
      } else {
        below.push_back(j);
      }
    }
    std::vector<int> hands;
    std::copy_if(below.begin(), below.end(), std::back_inserter(hands),
                 [&](int j) { return IsHandName(compact[j]); });
    if (hands.empty()) hands = below;
    if (hands.empty()) {
      Fail(clip, where,
           "no joint below the " + arm + " elbow " + Quoted(names[elbow]) +
               " (the wrist)");
    }
    if (hands.size() > 1) {
      Fail(clip, where,
           "several joints below the " + arm + " elbow " +
               Quoted(names[elbow]) +
               " could be the wrist: " + JoinNames(clip, hands));
    }
    const int wrist = hands[0];

    // 4. The side of the chain.
    for (const int j : {shoulder, wrist}) {
      if (side[j] && *side[j] != s) {
        Fail(clip, where,
             "the " + arm + " arm's chain " + Quoted(names[shoulder]) + " -> " +
                 Quoted(names[elbow]) + " -> " + Quoted(names[wrist]) +
                 " holds " + Quoted(names[j]) + ", marked " +
                 SideWord(*side[j]));
      }
    }
    chain[static_cast<int>(s)] = {shoulder, elbow, wrist};
    mapping[static_cast<int>(s)] = {names[shoulder], names[elbow], names[wrist],
                                    0};
  }

  // The two arms, and the rest pose's geometry.
  const std::array<int, 3>& right = chain[0];
  const std::array<int, 3>& left = chain[1];
  if (IsAncestorOrSelf(parents, right[0], left[1]) ||
      IsAncestorOrSelf(parents, left[0], right[1])) {
    const int shared =
        IsAncestorOrSelf(parents, right[0], left[1]) ? right[0] : left[0];
    Fail(clip, where,
         "the shoulder " + Quoted(names[shared]) +
             " is above both elbows: the arms' chains are not separate");
  }
  if (coincide(right[0], left[0])) {
    Fail(clip, where,
         "the shoulders " + Quoted(names[right[0]]) + " and " +
             Quoted(names[left[0]]) + " are at one point in the rest pose");
  }
  for (const Side s : kSides) {
    const std::array<int, 3>& c = chain[static_cast<int>(s)];
    const double upper = (p[c[1]] - p[c[0]]).norm();
    const double fore = (p[c[2]] - p[c[1]]).norm();
    // Human forearms (elbow to wrist) are 0.7 to 0.9 upper arms; anything
    // outside 1/4 to 4 is a wrong joint.
    if (!(upper > same && fore > same && fore < 4.0 * upper &&
          upper < 4.0 * fore)) {
      Fail(clip, where,
           std::string("implausible ") + SideWord(s) + " arm " +
               Quoted(names[c[0]]) + " -> " + Quoted(names[c[1]]) + " -> " +
               Quoted(names[c[2]]) + " in the rest pose: upper arm " +
               std::to_string(upper) + ", forearm " + std::to_string(fore));
    }
  }
  const int root = BodyRootJoint(clip, right[0], left[0]);
  const Eigen::Vector3d x = p[left[0]] - p[right[0]];
  Eigen::Vector3d up = 0.5 * (p[left[0]] + p[right[0]]) - p[root];
  up -= up.dot(x) / x.squaredNorm() * x;
  if (!(up.norm() > same)) {
    Fail(clip, where,
         "the root " + Quoted(names[root]) +
             " lies on the line through the shoulders in the rest pose");
  }
  return mapping;
}

int BodyRootJoint(const BvhClip& clip, int right_shoulder, int left_shoulder) {
  const std::vector<int>& parents = clip.parents();
  const int n = static_cast<int>(parents.size());
  // The shoulders' lowest common ancestor (the chest, or the root itself).
  int common = right_shoulder;
  while (common >= 0 && !IsAncestorOrSelf(parents, common, left_shoulder)) {
    common = parents[common];
  }
  if (common < 0) return 0;
  std::vector<int> below;  // from the BVH root up to common's parent
  for (int j = parents[common]; j >= 0; j = parents[j]) below.push_back(j);
  for (auto it = below.rbegin(); it != below.rend(); ++it) {
    int children = 0;
    for (int c = 0; c < n; ++c) {
      if (parents[c] == *it && !clip.IsEndSite(c)) ++children;
    }
    if (children >= 2) return *it;
  }
  return 0;
}

std::string MappingYaml(const std::array<ArmMapping, 2>& arms,
                        const std::string& root) {
  auto scalar = [](const std::string& name) {
    const bool plain =
        !name.empty() && std::all_of(name.begin(), name.end(), [](char c) {
          return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_' ||
                 c == '.' || c == '-';
        });
    if (plain) return name;
    std::string quoted = "\"";
    for (const char c : name) {
      if (c == '"' || c == '\\') quoted += '\\';
      quoted += c;
    }
    return quoted + "\"";
  };
  auto arm = [&](const ArmMapping& a) {
    return "{shoulder: " + scalar(a.shoulder) + ", elbow: " + scalar(a.elbow) +
           ", wrist: " + scalar(a.wrist) + "}";
  };
  return "{right: " + arm(arms[0]) + ", left: " + arm(arms[1]) +
         ", root: " + scalar(root) + "}";
}

}  // namespace qmocap::synth
