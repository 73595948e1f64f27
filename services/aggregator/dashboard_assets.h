#pragma once
// The dashboard's page, embedded in the binary at build time from services/aggregator/dashboard/
// (CMakeLists.txt writes dashboard_assets.cpp), so it works offline and never loads anything
// from elsewhere.

#include <string_view>
#include <vector>

namespace seek::aggregate {

struct Asset {
  const char* path;  // /index.html, /dashboard.css, /dashboard.js
  std::string_view content;
};

const std::vector<Asset>& dashboard_assets();

}  // namespace seek::aggregate
