"""The modules of report.py: data (report_data.json, statistics), figures, findings, page."""
