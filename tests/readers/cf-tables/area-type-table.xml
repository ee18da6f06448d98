<?xml version="1.0"?>
<!-- The CF checker loads an area-type table before it checks a file. mesoshock's files
     use no area_type, so none is listed here: the checker can run with no network
     (it fetches the published table otherwise). The standard name table is the
     published one, which .ci/setup installs (version 93). -->
<area_type_table>
  <version_number>13</version_number>
  <date>20 March 2025</date>
</area_type_table>
