// Errors for bad input. Library code throws InputError for anything that came
// from outside (a file, a flag, a value); every command catches it once in
// main(), prints the message and exits with kExitBadInput.
#ifndef QMOCAP_TRACKER_MODEL_ERROR_H_
#define QMOCAP_TRACKER_MODEL_ERROR_H_

#include <stdexcept>
#include <string>

namespace qmocap {

// Exit codes shared by every qmocap command.
inline constexpr int kExitOk = 0;
inline constexpr int kExitGateFailed = 1;
inline constexpr int kExitBadInput = 2;

// Bad input. what() reads "FILE: FIELD: message" (FILE and FIELD are left out
// when empty), e.g. "scene.yaml:12: key 'fps': must be > 0, got -3".
class InputError : public std::runtime_error {
 public:
  InputError(const std::string& file, const std::string& field,
             const std::string& message);
  explicit InputError(const std::string& message);

  const std::string& file() const { return file_; }
  const std::string& field() const { return field_; }

 private:
  std::string file_;
  std::string field_;
};

}  // namespace qmocap

#endif  // QMOCAP_TRACKER_MODEL_ERROR_H_
