<?xml version="1.0"?>
<!-- As area-type-table.xml: mesoshock's files name no region, so the list is empty. -->
<standardized_region_list>
  <version_number>5</version_number>
  <date>12 November 2024</date>
</standardized_region_list>
