#pragma once
namespace prismcad {
struct Profile {
  double b = 0;
};
struct Forward;
}  // namespace prismcad
