<?xml version="1.0" encoding="UTF-8"?>
<!-- Ping Viewer sensor logs: the v1 header opens with the UTF-16BE QString "PingViewer sensor log file". -->
<mime-info xmlns="http://www.freedesktop.org/standards/shared-mime-info">
  <mime-type type="application/x-pingviewer-log">
    <comment>Ping Viewer sensor log</comment>
    <magic priority="60">
      <match type="string" offset="4" value="\0P\0i\0n\0g\0V\0i\0e\0w\0e\0r"/>
    </magic>
    <glob pattern="*.bin" weight="20"/>
  </mime-type>
</mime-info>
