#pragma once
// The report page template (src/io/report/report.html), compiled in.

namespace coopmmr::io {

/// The page with the markers __COOPMMR_REPORT_DATA__ and __COOPMMR_REPORT_TITLE__.
const char* ReportTemplate();

}  // namespace coopmmr::io
