# Tests of the reports layer: one pipescan_add_test line per test file.
pipescan_add_test(reports/pdf_document LIBS pipescan::reports)
pipescan_add_test(reports/batch LIBS pipescan::reports)
pipescan_add_test(reports/inspection_analysis LIBS pipescan::reports)
pipescan_add_test(reports/report_figures LIBS pipescan::reports)
