<?xml version="1.0" encoding="UTF-8" standalone="no"?>
<!-- Lets Protégé resolve the owl:imports of the shipped ontologies to these files, offline. -->
<catalog prefer="public" xmlns="urn:oasis:names:tc:entity:xmlns:xml:catalog">
    <uri name="https://kitcomp.org/ontologies/kitting" uri="kitting.owl"/>
    <uri name="https://kitcomp.org/ontologies/soap-core" uri="soap-core.owl"/>
    <uri name="https://kitcomp.org/ontologies/soap" uri="soap.owl"/>
    <uri name="https://kitcomp.org/ontologies/fmea" uri="fmea.owl"/>
</catalog>
